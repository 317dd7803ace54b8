// bolter-deploy-gen DEPLOYMENT.yaml --out DIR [--pki PKI_DIR] [--prefix /opt/bolter]
//                   [--sysconfdir DIR] [--host H ...] [--target NAME]
//
// Writes one bundle per onboard computer of a multi-host deployment: everything that host runs
// besides the binaries, and nothing of the other hosts.
//   DIR/<host>/systemd/           bolter-<service>.service, bolter-joint-controller@.service,
//                                 bolter-<host>.target
//   DIR/<host>/etc/dds/<host>/    cyclone.xml, fast-<identity>.xml, <identity>.env and, for a
//                                 secured deployment, cyclone-security-<identity>.xml
//   DIR/<host>/etc/params/        the deployment's parameter file
//   DIR/<host>/etc/profiles/      the deployment's transport profile
//   DIR/<host>/etc/pki/           (secured, with --pki) ca_cert.pem, the governance variant,
//                                 permissions.p7s, identities/<id>_cert.pem and _key.pem of the
//                                 host's own participants only; never the CA's key. Without
//                                 --pki: MISSING.txt lists the files the host needs there.
// The paths inside refer to PREFIX (binaries in PREFIX/bin, DIR/<host>/etc installed as
// PREFIX/etc; --sysconfdir puts what is PREFIX/etc elsewhere, e.g. /etc/bolter). A bundle's
// systemd/ and etc/ are replaced on each run. `cmake --install` uses it for the single-host
// units of deployments/system.yaml (--target bolter.target). Exit 2 on bad input.
#include <fmt/format.h>
#include <bolter/log/log.hpp>

#include <algorithm>

#include <bolter/launcher/deployment.hpp>
#include <bolter/launcher/host_config.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

// GCC 12's false -Wnull-dereference in CLI11's string helpers (as in bolter/transport/cli.hpp,
// without linking the transport).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
#pragma GCC diagnostic pop

namespace fs = std::filesystem;
namespace bl = bolter::launcher;

namespace {

void write_file(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream out(p);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

void copy_file(const fs::path& from, const fs::path& to, fs::perms perms) {
  fs::create_directories(to.parent_path());
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
  fs::permissions(to, perms);
}

// The security files of host h's bundle under bundle/etc/pki, taken from the PKI directory:
// the CA certificate, the signed documents, and each of the host's identities' certificate and
// private key (0600). Only those: the CA's key and other identities' keys stay in the PKI.
// Without a PKI, MISSING.txt names what belongs there.
void write_pki(const bl::Deployment& d, const bl::Host& h, const fs::path& bundle_pki,
               const std::optional<fs::path>& pki) {
  const auto& protection = d.security->protection;
  const auto rw = fs::perms::owner_read | fs::perms::owner_write;
  const auto public_file = rw | fs::perms::group_read | fs::perms::others_read;
  std::string missing = fmt::format(
      "# Generated without --pki: host {}'s security files are not in this bundle. Generate it\n"
      "# again with bolter-deploy-gen --pki PKI_DIR (tools/security/bolter-pki.sh), or put\n"
      "# these files of the PKI here (relative to this directory):\n",
      h.name);
  bool first = true;
  for (const auto& id : bl::host_identities(d, &h)) {
    const auto rel = bl::security_paths("", protection, id);
    if (first) {
      for (const auto& f : {rel.ca_cert, rel.governance, rel.permissions}) {
        if (pki) copy_file(*pki / f, bundle_pki / f, public_file);
        missing += f.string() + "\n";
      }
      first = false;
    }
    if (pki) {
      copy_file(*pki / rel.cert, bundle_pki / rel.cert, public_file);
      copy_file(*pki / rel.key, bundle_pki / rel.key, rw);
    }
    missing += rel.cert.string() + "\n" + rel.key.string() + "\n";
  }
  if (pki)
    fs::permissions(bundle_pki / "identities", fs::perms::owner_all);
  else
    write_file(bundle_pki / "MISSING.txt", missing);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bolter-deploy-gen: per-host DDS configurations and systemd units"};
  bolter::log::Program log_program{"bolter-deploy-gen"};
  bolter::log::add_options(app, log_program);
  std::string deployment, out_dir, pki_dir, prefix = "/opt/bolter", sysconfdir, target;
  std::vector<std::string> only;
  app.add_option("deployment", deployment, "Multi-host deployment file")->required();
  app.add_option("--out", out_dir, "Output directory")->required();
  app.add_option("--pki", pki_dir,
                 "PKI directory (tools/security/bolter-pki.sh): each bundle gets its host's "
                 "identities from it");
  app.add_option("--prefix", prefix, "Installation prefix the files refer to");
  app.add_option("--sysconfdir", sysconfdir,
                 "Where DIR/<host>/etc is installed (default PREFIX/etc)");
  app.add_option("--host", only, "Only these hosts (repeatable; default all)");
  app.add_option("--target", target, "Name of the host's target (default bolter-<host>.target)");
  if (auto rc = bolter::log::parse(app, log_program, argc, argv)) return *rc;
  bolter::log::init(log_program);
  try {
    const auto d = bl::parse_deployment_file(deployment);
    if (d.hosts.empty())
      throw bl::DeploymentError(
          fmt::format("{}: no 'hosts' section: nothing to generate per host", deployment));
    for (const auto& h : only) bl::find_host(d, h);
    std::optional<fs::path> pki;
    if (!pki_dir.empty()) {
      if (!d.security)
        throw bl::DeploymentError(fmt::format(
            "{}: --pki given but the deployment has no 'security' section", deployment));
      pki = fs::absolute(pki_dir);
      if (!fs::is_directory(*pki))
        throw bl::DeploymentError(fmt::format("--pki: {} is not a directory", pki_dir));
      // Every host's files exist before any bundle is written (else an error naming the file).
      for (const auto& h : d.hosts)
        for (const auto& id : bl::host_identities(d, &h))
          bl::security_files(*pki, d.security->protection, id);
    }
    if (!target.empty() && only.size() != 1 && d.hosts.size() != 1)
      throw bl::DeploymentError("--target names one host's target: give exactly one --host");
    if (!target.empty() && fs::path(target).extension() != ".target")
      throw bl::DeploymentError(fmt::format("--target '{}': not a .target unit name", target));
    const fs::path pre = prefix;
    auto layout = bl::unit_layout(pre);
    if (!sysconfdir.empty()) layout.etc_dir = sysconfdir;
    layout.target = target;
    for (const auto& h : d.hosts) {
      if (!only.empty() && std::find(only.begin(), only.end(), h.name) == only.end()) continue;
      const auto host_dir = fs::path(out_dir) / h.name;
      const auto dds_rel = fs::path("etc") / "dds" / h.name;
      // The generator's own parts of the bundle are replaced whole: no file of an earlier run
      // (another host's key, an old identity) survives.
      fs::remove_all(host_dir / "systemd");
      fs::remove_all(host_dir / "etc");
      // Paths in the files are the installed ones; contents are written under host_dir.
      const auto cfg = bl::host_dds(
          d, &h, layout.etc_dir / "dds" / h.name,
          d.security ? std::optional<fs::path>(layout.etc_dir / "pki") : std::nullopt, false);
      for (const auto& [path, text] : cfg.files)
        write_file(host_dir / dds_rel / path.filename(), text);
      for (const auto& p : d.processes) {
        if (p.host != h.name) continue;
        std::string env =
            fmt::format("BOLTER_DDS_VENDOR={}\nBOLTER_DDS_DOMAIN={}\n", p.vendor, d.domain);
        for (const auto& [k, v] : cfg.env.at(bl::identity_of(p))) env += k + "=" + v + "\n";
        write_file(host_dir / dds_rel / (p.name + ".env"), env);
      }
      for (const auto& [name, text] : bl::systemd_units(d, h, layout))
        write_file(host_dir / "systemd" / name, text);
      for (const auto& file : {d.params, d.geometry})
        if (!file.empty())
          copy_file(file, host_dir / "etc" / "params" / file.filename(),
                    fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read |
                        fs::perms::others_read);
      if (!d.transport_profile.empty())
        copy_file(d.transport_profile,
                  host_dir / "etc" / "profiles" / d.transport_profile.filename(),
                  fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read |
                      fs::perms::others_read);
      if (d.security) write_pki(d, h, host_dir / "etc" / "pki", pki);
      std::cout << "bolter-deploy-gen: host " << h.name << ": bundle " << host_dir.string()
                << (d.security && !pki ? " (no security files: no --pki)" : "") << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "bolter-deploy-gen: error: " << e.what() << std::endl;
    return 2;
  }
  return 0;
}
