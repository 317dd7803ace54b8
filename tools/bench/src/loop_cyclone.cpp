// The raw Cyclone DDS floor loop: C API with the idlc types of idl/bolter.idl, the project's topic
// names, commands written from the state reader's data-available listener. No project code.
#include <bolter_gen/cyclone/bolter.h>
#include <dds/dds.h>

#include <stdexcept>
#include <string>
#include <thread>

#include "loop_core.hpp"

namespace bolter::bench::loop {

namespace {

dds_entity_t check(dds_entity_t e, const char* what) {
  if (e < 0)
    throw std::runtime_error(std::string("Cyclone DDS: cannot create ") + what + ": " +
                             dds_strretcode(e));
  return e;
}

// The hot-path QoS of the project (keep-last 1, volatile, best-effort or reliable), with the
// policies its Cyclone backend sets on every endpoint: XCDR1 only, no auto-dispose.
dds_qos_t* hot_qos(const Config& cfg) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, cfg.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(q, 1, &xcdr1);
  dds_qset_writer_data_lifecycle(q, false);
  return q;
}

std::string state_topic(int joint) { return "bolter/joint_state/" + std::to_string(joint); }

class CyclonePlant final : public PlantTransport {
 public:
  CyclonePlant(const Config& cfg, Plant& plant) : plant_(plant) {
    participant_ =
        check(dds_create_participant(static_cast<dds_domainid_t>(cfg.domain), nullptr, nullptr),
              "participant");
    dds_qos_t* q = hot_qos(cfg);
    for (int j = 1; j <= kJoints; ++j) {
      const auto t = check(dds_create_topic(participant_, &bolter_msg_JointState_desc,
                                            state_topic(j).c_str(), nullptr, nullptr),
                           "state topic");
      writers_[static_cast<std::size_t>(j - 1)] =
          check(dds_create_writer(participant_, t, q, nullptr), "state writer");
      out_[static_cast<std::size_t>(j - 1)].joint = static_cast<std::uint8_t>(j);
    }
    const auto ct = check(dds_create_topic(participant_, &bolter_msg_ValveCommand_desc,
                                           "bolter/valve_command", nullptr, nullptr),
                          "command topic");
    dds_listener_t* l = dds_create_listener(this);
    dds_lset_data_available(l, &CyclonePlant::on_data);
    reader_ = check(dds_create_reader(participant_, ct, q, l), "command reader");
    dds_delete_listener(l);
    dds_delete_qos(q);
  }
  ~CyclonePlant() override { dds_delete(participant_); }

  bool matched() override {
    dds_subscription_matched_status_t sm{};
    dds_get_subscription_matched_status(reader_, &sm);
    if (sm.current_count < static_cast<std::uint32_t>(kJoints)) return false;
    for (const auto w : writers_) {
      dds_publication_matched_status_t pm{};
      dds_get_publication_matched_status(w, &pm);
      if (pm.current_count < 1) return false;
    }
    return true;
  }

  void publish(std::uint64_t tick, const std::array<double, kJoints>& q) override {
    for (std::size_t j = 0; j < kJoints; ++j) {
      out_[j].header.seq = tick + 1;
      out_[j].header.tick = tick;
      out_[j].position = q[j];
      dds_write(writers_[j], &out_[j]);
    }
  }

 private:
  static void on_data(dds_entity_t reader, void* arg) {
    auto* self = static_cast<CyclonePlant*>(arg);
    void* samples[1] = {&self->in_};
    dds_sample_info_t info;
    while (dds_take(reader, samples, &info, 1, 1) > 0)
      if (info.valid_data)
        self->plant_.on_command(self->in_.joint, self->in_.state_tick, self->in_.spool_command);
  }

  Plant& plant_;
  dds_entity_t participant_ = 0;
  std::array<dds_entity_t, kJoints> writers_{};
  dds_entity_t reader_ = 0;
  std::array<bolter_msg_JointState, kJoints> out_{};
  bolter_msg_ValveCommand in_{};
};

struct CycloneController {
  dds_entity_t writer = 0;
  bolter_msg_JointState in{};
  bolter_msg_ValveCommand out{};
  int joint = 0;

  static void on_data(dds_entity_t reader, void* arg) {
    auto* self = static_cast<CycloneController*>(arg);
    void* samples[1] = {&self->in};
    dds_sample_info_t info;
    while (dds_take(reader, samples, &info, 1, 1) > 0) {
      if (!info.valid_data) continue;
      self->out.header.seq = self->in.header.tick + 1;
      self->out.header.tick = self->in.header.tick;
      self->out.state_tick = self->in.header.tick;
      self->out.spool_command = controller_command(self->joint, self->in.position);
      dds_write(self->writer, &self->out);
    }
  }
};

}  // namespace

std::unique_ptr<PlantTransport> make_cyclone_plant(const Config& cfg, Plant& plant) {
  return std::make_unique<CyclonePlant>(cfg, plant);
}

void run_cyclone_controller(const Config& cfg, const std::function<bool()>& stop) {
  const auto p =
      check(dds_create_participant(static_cast<dds_domainid_t>(cfg.domain), nullptr, nullptr),
            "participant");
  CycloneController c;
  c.joint = cfg.joint;
  c.out.joint = static_cast<std::uint8_t>(cfg.joint);
  dds_qos_t* q = hot_qos(cfg);
  const auto ct = check(
      dds_create_topic(p, &bolter_msg_ValveCommand_desc, "bolter/valve_command", nullptr, nullptr),
      "command topic");
  c.writer = check(dds_create_writer(p, ct, q, nullptr), "command writer");
  const auto st = check(dds_create_topic(p, &bolter_msg_JointState_desc,
                                         state_topic(cfg.joint).c_str(), nullptr, nullptr),
                        "state topic");
  dds_listener_t* l = dds_create_listener(&c);
  dds_lset_data_available(l, &CycloneController::on_data);
  check(dds_create_reader(p, st, q, l), "state reader");
  dds_delete_listener(l);
  dds_delete_qos(q);
  while (!stop()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  dds_delete(p);
}

}  // namespace bolter::bench::loop
