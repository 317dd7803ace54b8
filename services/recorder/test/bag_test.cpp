// The bag format, the sample codec and the batching sink, without DDS.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <bolter/msgs/testing/sample_generator.hpp>
#include <filesystem>
#include <fstream>
#include <thread>

#include "bolter/msgs/idl_text.hpp"
#include "bolter/recorder/bag.hpp"
#include "bolter/recorder/recording_sink.hpp"
#include "bolter/recorder/sample_codec.hpp"

namespace fs = std::filesystem;
namespace br = bolter::recorder;
namespace msg = bolter::msg;
using ::testing::HasSubstr;

namespace {

class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / ("bolter-bag-test-" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

msg::JointState joint_state(std::uint64_t tick, std::uint8_t joint) {
  msg::JointState s;
  s.joint(joint);
  s.header().seq(tick + 1);
  s.header().tick(tick);
  s.header().stamp_ns(static_cast<std::int64_t>(tick) * 1000000);
  s.position(0.1 * static_cast<double>(tick) + joint);
  s.velocity(-1.5);
  s.status_flags(4);
  return s;
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const br::BagError& e) {
    return e.what();
  }
  return "(no error)";
}

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

}  // namespace

TEST(Bag, StoresSamplesMetadataFilesAndTypesAndReadsThemBack) {
  TempDir dir;
  const auto file = dir / "a.bag";
  const auto s1 = br::encode(joint_state(0, 1));
  const auto s2 = br::encode(joint_state(0, 2));
  {
    br::BagWriter w(file);
    w.set_metadata("software_version", "v1");
    w.add_file("params", "/x/joints.yaml", "defaults: {}\n");
    const auto t =
        w.add_topic("bolter/joint_state", "bolter::msg::JointState",
                    bolter::msgs::idl_definition("bolter::msg::JointState"), "best_effort");
    w.begin();
    const auto wid = w.add_writer(t, "00ff");
    w.add_sample({t, wid, 10, 20, 1, 0, s1});
    w.add_sample({t, wid, 11, 21, std::nullopt, std::nullopt, s2});
    w.commit();
    w.finish();
  }
  br::BagReader r(file);
  EXPECT_TRUE(r.complete());
  EXPECT_EQ(r.metadata().at("software_version"), "v1");
  ASSERT_EQ(r.files().size(), 1u);
  EXPECT_EQ(r.files()[0].content, "defaults: {}\n");
  ASSERT_EQ(r.topics().size(), 1u);
  EXPECT_THAT(r.topics()[0].idl, HasSubstr("struct JointState"));
  ASSERT_EQ(r.writers().size(), 1u);
  EXPECT_EQ(r.writers()[0].guid, "00ff");
  std::vector<std::vector<std::byte>> got;
  std::vector<std::optional<std::uint64_t>> seqs;
  r.for_each_sample({}, [&](const br::SampleView& v) {
    got.emplace_back(v.data.begin(), v.data.end());
    seqs.push_back(v.seq);
    EXPECT_EQ(v.receive_ns - v.source_ns, 10);
    return true;
  });
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0], s1);
  EXPECT_EQ(got[1], s2);
  EXPECT_EQ(seqs[0], 1u);
  EXPECT_EQ(seqs[1], std::nullopt);
  EXPECT_FALSE(fs::exists(file.string() + "-wal")) << "a finished bag is one file";
}

TEST(Bag, RefusesToOverwriteARecordingUnlessAsked) {
  TempDir dir;
  const auto file = dir / "a.bag";
  { br::BagWriter w(file); }
  EXPECT_THAT(error_of([&] { br::BagWriter w(file); }), HasSubstr("already exists"));
  EXPECT_NO_THROW(br::BagWriter(file, true));
}

TEST(Bag, AnUncommittedBatchIsInvisibleAndACommittedOneSurvivesWithoutFinish) {
  TempDir dir;
  const auto file = dir / "a.bag";
  br::BagWriter w(file);
  const auto t = w.add_topic("bolter/joint_state", "bolter::msg::JointState", "", "q");
  const auto bytes = br::encode(joint_state(1, 1));
  w.begin();
  const auto wid = w.add_writer(t, "01");
  w.add_sample({t, wid, 0, 0, 2, 1, bytes});
  w.commit();
  w.begin();
  w.add_sample({t, wid, 0, 0, 3, 2, bytes});  // still open
  br::BagReader r(file);                      // another connection, as after a crash
  EXPECT_EQ(r.sample_count(), 1);
  EXPECT_FALSE(r.complete());
}

TEST(Bag, BadFilesGiveAnErrorNamingTheProblem) {
  TempDir dir;
  EXPECT_THAT(error_of([&] { br::BagReader r(dir / "missing.bag"); }), HasSubstr("no such file"));
  write_text(dir / "empty.bag", "");
  EXPECT_THAT(error_of([&] { br::BagReader r(dir / "empty.bag"); }), HasSubstr("empty file"));
  write_text(dir / "text.bag", "time,q1\n0,1\n");
  EXPECT_THAT(error_of([&] { br::BagReader r(dir / "text.bag"); }),
              HasSubstr("not an SQLite database"));
  {  // somebody else's SQLite file
    sqlite3* db = nullptr;
    sqlite3_open((dir / "foreign.db").c_str(), &db);
    sqlite3_exec(db, "CREATE TABLE t(x); INSERT INTO t VALUES (1)", nullptr, nullptr, nullptr);
    sqlite3_close(db);
  }
  EXPECT_THAT(error_of([&] { br::BagReader r(dir / "foreign.db"); }),
              HasSubstr("without a bolter_bag table"));
  {  // a newer format version
    br::BagWriter w(dir / "future.bag");
    w.finish();
  }
  {
    sqlite3* db = nullptr;
    sqlite3_open((dir / "future.bag").c_str(), &db);
    sqlite3_exec(db, "UPDATE bolter_bag SET value = '99' WHERE key = 'version'", nullptr, nullptr,
                 nullptr);
    sqlite3_close(db);
  }
  EXPECT_THAT(error_of([&] { br::BagReader r(dir / "future.bag"); }),
              HasSubstr("version 99 is not supported"));
  {  // truncated: a finished bag with enough samples to span many pages, cut in half
    br::BagWriter w(dir / "cut.bag");
    const auto t = w.add_topic("bolter/joint_state", "bolter::msg::JointState", "", "q");
    w.begin();
    const auto wid = w.add_writer(t, "01");
    std::vector<std::vector<std::byte>> keep;
    for (std::uint64_t k = 0; k < 5000; ++k) {
      keep.push_back(br::encode(joint_state(k, 1)));
      w.add_sample({t, wid, 0, 0, k + 1, k, keep.back()});
    }
    w.commit();
    w.finish();
  }
  fs::resize_file(dir / "cut.bag", fs::file_size(dir / "cut.bag") / 2);
  EXPECT_THAT(error_of([&] {
                br::BagReader r(dir / "cut.bag");
                r.for_each_sample({}, [](const br::SampleView&) { return true; });
              }),
              HasSubstr("truncated or corrupt"));
}

TEST(SampleCodec, FlattensEveryFieldByReflectionWithExactValues) {
  const auto s = joint_state(7, 3);
  const auto* codec = br::find_codec("bolter::msg::JointState");
  ASSERT_NE(codec, nullptr);
  std::vector<br::FieldValue> fields;
  ASSERT_TRUE(codec->flatten(br::encode(s), fields));
  std::vector<std::string> names;
  for (const auto& f : fields) names.push_back(f.name);
  EXPECT_EQ(names, codec->columns());
  EXPECT_THAT(names, ::testing::ElementsAre("joint", "header.seq", "header.stamp_ns", "header.tick",
                                            "position", "velocity", "pressure_a", "pressure_b",
                                            "spool_position", "status_flags"));
  EXPECT_EQ(fields[0].text, "3");
  EXPECT_TRUE(fields[0].key);
  EXPECT_EQ(fields[3].text, "7");
  EXPECT_EQ(std::stod(fields[4].text), s.position()) << "%.17g round-trips";
  EXPECT_EQ(codec->key(br::encode(s)), "3");
  const auto h = codec->header(br::encode(s));
  ASSERT_TRUE(h);
  EXPECT_EQ(h->seq, 8u);
  EXPECT_EQ(h->tick, 7u);
}

TEST(SampleCodec, BoundedSequencesGiveFixedColumnsAndEnumsTheirNames) {
  auto st = bolter::msgs::testing::make_sample<msg::ShaperStatus>(5, 2);
  st.amplitudes({0.25, 0.5, 0.25});
  const auto* codec = br::find_codec("bolter::msg::ShaperStatus");
  std::vector<br::FieldValue> fields;
  ASSERT_TRUE(codec->flatten(br::encode(st), fields));
  EXPECT_EQ(fields.size(), codec->columns().size());
  auto find = [&](const std::string& n) {
    for (const auto& f : fields)
      if (f.name == n) return f.text;
    return std::string("(absent)");
  };
  EXPECT_EQ(find("amplitudes.size"), "3");
  EXPECT_EQ(find("amplitudes[2]"), "0.25");
  EXPECT_EQ(find("amplitudes[3]"), "");
  EXPECT_EQ(find("amplitudes[15]"), "");
  msg::GoalStatus gs;
  gs.state(msg::GOAL_REJECTED);
  ASSERT_TRUE(br::find_codec("bolter::msg::GoalStatus")->flatten(br::encode(gs), fields));
  EXPECT_EQ(find("state"), "GOAL_REJECTED");
}

TEST(SampleCodec, MalformedBytesAndUnknownTypesAreRefused) {
  const auto* codec = br::find_codec("bolter::msg::JointState");
  auto bytes = br::encode(joint_state(1, 1));
  std::vector<br::FieldValue> fields;
  EXPECT_FALSE(codec->flatten(std::span(bytes).first(10), fields));
  bytes[1] = std::byte{7};  // XCDR2 header
  EXPECT_FALSE(codec->flatten(bytes, fields));
  EXPECT_EQ(br::find_codec("other::Type"), nullptr);
}

TEST(IdlText, EveryRecordedTypeCarriesItsDefinitionAndWhatItUses) {
  const auto idl = bolter::msgs::idl_definition("bolter::msg::GoalStatus");
  EXPECT_THAT(idl, HasSubstr("struct GoalStatus"));
  EXPECT_THAT(idl, HasSubstr("struct SampleHeader"));
  EXPECT_THAT(idl, HasSubstr("enum GoalState"));
  EXPECT_THAT(idl, ::testing::Not(HasSubstr("struct JointState")));
  EXPECT_THAT(idl, HasSubstr("module bolter { module msg {"));
  EXPECT_EQ(bolter::msgs::idl_definition("bolter::msg::NoSuchType"), "");
  EXPECT_FALSE(bolter::msgs::software_version().empty());
}

TEST(RecordingSink, CommitsWithinItsPeriodAndEverythingOnStop) {
  TempDir dir;
  const auto file = dir / "a.bag";
  br::BagWriter w(file);
  std::atomic<int> commits{0};
  br::RecordingSink sink(w, {std::chrono::milliseconds(20)},
                         [&](const br::SinkStats&) { ++commits; });
  const int t = sink.add_topic("bolter/joint_state", "bolter::msg::JointState", "q");
  sink.start();
  const br::Guid g1{1}, g2{2};
  sink.push(t, g1, 1, 2, br::encode(joint_state(0, 1)));
  sink.push(t, g2, 1, 2, br::encode(joint_state(0, 2)));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (commits == 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_GE(commits.load(), 1);
  EXPECT_EQ(br::BagReader(file).sample_count(), 2) << "committed without stop()";
  sink.push(t, g1, 1, 2, br::encode(joint_state(1, 1)));
  sink.stop();
  w.finish();
  br::BagReader r(file);
  EXPECT_EQ(r.sample_count(), 3);
  EXPECT_EQ(r.writers().size(), 2u) << "one row per writer GUID";
  std::vector<std::uint64_t> ticks;
  r.for_each_sample({}, [&](const br::SampleView& v) {
    ticks.push_back(v.tick.value_or(99));
    return true;
  });
  EXPECT_EQ(ticks, (std::vector<std::uint64_t>{0, 0, 1})) << "header extracted";
}

TEST(RecordingSink, RefusesACommitPeriodAboveTheCrashLossBound) {
  TempDir dir;
  br::BagWriter w(dir / "a.bag");
  EXPECT_THAT(error_of([&] { br::RecordingSink s(w, {std::chrono::milliseconds(101)}); }),
              HasSubstr("(0, 100] ms"));
}
