#include <fmt/format.h>

#include <cstdio>
#include <fstream>
#include <map>

#include "bolter/bag/bag_tools.hpp"
#include "bolter/recorder/sample_codec.hpp"

namespace bolter::bag {
namespace {

constexpr std::uint64_t kProgressEvery = 20000;

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::int64_t first_receive_ns(const Recording& bag) {
  std::int64_t t0 = 0;
  bag.for_each_sample({}, [&](const recorder::SampleView& v) {
    t0 = v.receive_ns;
    return false;
  });
  return t0;
}

}  // namespace

std::uint64_t export_csv(const Recording& bag, const std::string& topic, std::ostream& out,
                         const ExportOptions& options, const Progress& progress) {
  const auto* t = bag.find_topic(topic);
  if (!t) {
    std::string known;
    for (const auto& k : bag.topics()) known += (known.empty() ? "" : ", ") + k.name;
    throw recorder::BagError(bag.file().string() + ": no topic '" + topic +
                             "' in this recording (it has: " + known + ")");
  }
  const auto* codec = recorder::find_codec(t->type_name);
  if (!codec)
    throw recorder::BagError("topic '" + topic + "' holds type " + t->type_name +
                             ", which this build does not know");
  const auto columns = codec->columns();
  std::vector<std::size_t> pick;  // indices into the flat fields
  if (options.fields.empty()) {
    for (std::size_t i = 0; i < columns.size(); ++i) pick.push_back(i);
  } else {
    for (const auto& f : options.fields) {
      const auto it = std::find(columns.begin(), columns.end(), f);
      if (it == columns.end()) {
        std::string known;
        for (const auto& c : columns) known += (known.empty() ? "" : ", ") + c;
        throw recorder::BagError("type " + t->type_name + " has no field '" + f +
                                 "' (fields: " + known + ")");
      }
      pick.push_back(static_cast<std::size_t>(it - columns.begin()));
    }
  }
  std::map<std::int64_t, std::string> guid;
  for (const auto& w : bag.writers()) guid[w.id] = w.guid;
  out << "receive_s,source_ns,writer";
  for (auto i : pick) out << ',' << csv_cell(columns[i]);
  out << '\n';
  const auto t0 = first_receive_ns(bag);
  recorder::SampleFilter filter;
  filter.topic_ids = {t->id};
  std::vector<recorder::FieldValue> fields;
  std::uint64_t rows = 0, seen = 0, bad = 0;
  bag.for_each_sample(filter, [&](const recorder::SampleView& v) {
    ++seen;
    if (progress && seen % kProgressEvery == 0) progress(seen, 0);
    if (!codec->flatten(v.data, fields)) {
      ++bad;
      return true;
    }
    if (options.key) {
      std::string k;
      for (const auto& f : fields)
        if (f.key) k += (k.empty() ? "" : ",") + f.text;
      if (k != *options.key) return true;
    }
    out << fmt::format("{:.9f},{},{}", static_cast<double>(v.receive_ns - t0) * 1e-9, v.source_ns,
                       guid[v.writer_id]);
    for (auto i : pick) out << ',' << csv_cell(fields[i].text);
    out << '\n';
    ++rows;
    return true;
  });
  if (bad > 0)
    throw recorder::BagError(fmt::format("{}: {} sample(s) of '{}' are not well-formed {}",
                                         bag.file().string(), bad, topic, t->type_name));
  return rows;
}

void plot_csv(const fs::path& csv, const std::vector<std::string>& fields, const fs::path& png,
              const std::string& title) {
  if (fields.empty()) throw recorder::BagError("--plot needs at least one field");
  const auto script = fs::path(png.string() + ".gp");
  {
    std::ofstream gp(script);
    gp << "set terminal pngcairo size 1200,700\n"
       << "set output '" << png.string() << "'\n"
       << "set datafile separator ','\n"
       << "set key autotitle columnhead\n"
       << "set title '" << title << "' noenhanced\n"
       << "set xlabel 'receive time, s'\nset grid\nplot ";
    // Field i is column 4 + i of the CSV (receive_s, source_ns, writer come first).
    for (std::size_t i = 0; i < fields.size(); ++i)
      gp << (i ? ", " : "") << "'" << csv.string() << "' using 1:" << 4 + i
         << " with lines noenhanced";
    gp << "\n";
  }
  const std::string cmd = "gnuplot " + script.string() + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) throw recorder::BagError("cannot run gnuplot");
  std::string output;
  char buf[512];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) output.append(buf, n);
  const int rc = ::pclose(p);
  if (rc != 0)
    throw recorder::BagError("gnuplot failed (is gnuplot installed? tools/setup-deps.sh): " +
                             output);
}

}  // namespace bolter::bag
