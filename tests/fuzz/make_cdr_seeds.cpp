// fuzz_make_cdr_seeds DIR: writes the msgs_cdr fuzz target's seeds, two per topic type (the
// type's index byte, then a serialized sample from the test sample generator). The kept corpus
// in tests/fuzz/corpus/msgs_cdr came from this; rerun it after an IDL change.
#include <bolter/msgs/testing/sample_generator.hpp>
#include <bolter/transport/detail/endpoint_impl.hpp>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace bt = bolter::transport;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_cdr_seeds DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  int index = 0, written = 0;
  auto emit = [&]<class T>(const T*, const char* c_name) {
    const auto& type = bt::detail::type_support<T>();
    for (std::uint64_t seed = 1; seed <= 2; ++seed) {
      const T sample = bolter::msgs::testing::make_sample<T>(seed);
      std::vector<std::byte> bytes;
      type.serialize(&sample, bytes);
      std::ofstream f(dir + "/" + c_name + "-" + std::to_string(seed) + ".bin", std::ios::binary);
      const char tag = static_cast<char>(index);
      f.write(&tag, 1);
      f.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
      ++written;
    }
    ++index;
  };
#define BOLTER_SEED_TYPE_(scope, name, c_name) \
  emit(static_cast<const ::scope::name*>(nullptr), #c_name);
  BOLTER_MSGS_FOR_EACH_STRUCT(BOLTER_SEED_TYPE_)
#undef BOLTER_SEED_TYPE_
  std::printf("fuzz_make_cdr_seeds: %d seeds in %s\n", written, dir.c_str());
  return 0;
}
