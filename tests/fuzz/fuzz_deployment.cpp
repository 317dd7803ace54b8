// The launcher's deployment file parser (deploy/deployments/*.yaml): a deployment, or
// DeploymentError. The file name places relative paths; none of them is opened for writing.
#include <yaml-cpp/exceptions.h>
#include <bolter/launcher/deployment.hpp>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)bolter::launcher::parse_deployment(text, "/nonexistent/fuzz/deployment.yaml");
  } catch (const bolter::launcher::DeploymentError& e) {
    bolter::fuzz::expect_message("deployment", e);
  } catch (const YAML::Exception& e) {
    bolter::fuzz::fail("deployment", std::string("a raw yaml-cpp error escaped: ") + e.what());
  }
  return 0;
}
