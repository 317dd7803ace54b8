// bolter-bench-steps: CPU cost of the per-sample steps the transport adds on its Cyclone path,
// next to what the raw C API does for the same sample (Google Benchmark). It explains the
// round-trip overhead bolter-bench-rtt measures: one round trip is two writes and two takes.
//
// The in-process write->take cases start a Cyclone participant, so they run only inside a
// private network namespace (tools/bolter-isolated); elsewhere they are skipped.
#include <benchmark/benchmark.h>
#include <bolter_gen/cyclone/bolter.h>
#include <dds/dds.h>

#include <bolter/transport/transport.hpp>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

namespace bt = bolter::transport;
using bolter::msg::JointState;

JointState sample() {
  JointState s;
  s.joint(3);
  s.header().seq(42);
  s.position(0.25);
  s.pressure_a(12e6);
  return s;
}

const bt::detail::TypeSupport& support() { return bt::detail::type_support<JointState>(); }

void BM_TransportCheckBounds(benchmark::State& state) {
  const JointState s = sample();
  for (auto _ : state) {
    support().check_bounds(&s);
  }
}
BENCHMARK(BM_TransportCheckBounds);

// Includes the bounds check, the zero-filled buffer and Fast CDR.
void BM_TransportSerialize(benchmark::State& state) {
  const JointState s = sample();
  std::vector<std::byte> buf;
  for (auto _ : state) {
    support().serialize(&s, buf);
    benchmark::DoNotOptimize(buf.data());
  }
}
BENCHMARK(BM_TransportSerialize);

void BM_TransportDeserialize(benchmark::State& state) {
  const JointState s = sample();
  std::vector<std::byte> buf;
  support().serialize(&s, buf);
  JointState out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(support().deserialize(buf.data(), buf.size(), &out));
  }
}
BENCHMARK(BM_TransportDeserialize);

bool isolated(benchmark::State& state) {
  if (std::getenv("BOLTER_ISOLATED_NETNS") == nullptr) {
    state.SkipWithError("needs a private network namespace: run through tools/bolter-isolated");
    return false;
  }
  return true;
}

// Cyclone C API: dds_write of the idlc struct to a local reader, dds_take back (same QoS
// policies as the transport's "control" profile, without the deadline: no timers involved).
void BM_CycloneRawWriteTake(benchmark::State& state) {
  if (!isolated(state)) {
    return;
  }
  const dds_entity_t pp = dds_create_participant(DDS_DOMAIN_DEFAULT, nullptr, nullptr);
  const std::string name = "bench_steps_raw_" + std::to_string(::getpid());
  const dds_entity_t tp =
      dds_create_topic(pp, &bolter_msg_JointState_desc, name.c_str(), nullptr, nullptr);
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(q, 1, &xcdr1);
  const dds_entity_t wr = dds_create_writer(pp, tp, q, nullptr);
  const dds_entity_t rd = dds_create_reader(pp, tp, q, nullptr);
  dds_delete_qos(q);
  bolter_msg_JointState in{};
  bolter_msg_JointState out{};
  in.joint = 3;
  void* ptrs[1] = {&out};
  dds_sample_info_t info;
  for (auto _ : state) {
    ++in.header.seq;
    dds_write(wr, &in);
    benchmark::DoNotOptimize(dds_take(rd, ptrs, &info, 1, 1));
  }
  dds_delete(pp);
}
BENCHMARK(BM_CycloneRawWriteTake);

// The transport on Cyclone: Writer<JointState>::write (serialize + dds_writecdr) to a local
// polling reader, Reader::take (dds_takecdr + deserialize).
void BM_CycloneTransportWriteTake(benchmark::State& state) {
  if (!isolated(state)) {
    return;
  }
  const std::string topic = "bench_steps_transport_" + std::to_string(::getpid());
  const std::string type(bolter::msgs::type_name<JointState>());
  auto p = bt::Participant::create({.vendor = bt::Vendor::kCyclone,
                                    .domain = std::nullopt,
                                    .name = "bolter-bench-steps",
                                    .config_file = {},
                                    .extra_topics = {{topic, type, "control"}}});
  const bt::QosProfile qos = bt::qos_profile("control").with_deadline(std::nullopt);
  auto w = p.create_writer<JointState>(
      topic, bt::WriterOptions{.profile = {}, .qos = qos, .on_status = {}});
  auto r = p.create_reader<JointState>(
      topic,
      bt::ReaderOptions<JointState>{.profile = {}, .qos = qos, .on_status = {}, .on_sample = {}});
  JointState in = sample();
  JointState out;
  for (auto _ : state) {
    in.header().seq(in.header().seq() + 1);
    w.write(in);
    benchmark::DoNotOptimize(r.take(out));
  }
}
BENCHMARK(BM_CycloneTransportWriteTake);

}  // namespace

BENCHMARK_MAIN();
