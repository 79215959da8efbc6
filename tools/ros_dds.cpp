#include "tools/ros_dds.h"

#include <chrono>
#include <thread>

#include "sensors/config_error.h"

namespace cellwatch::tools {

RosNode::RosNode(int domain) {
  participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  if (participant_ < 0)
    throw ConfigError("DDS: cannot join domain " + std::to_string(domain) + ": " + dds_strretcode(participant_) +
                      " (check CYCLONEDDS_URI)");
}

RosNode::~RosNode() { dds_delete(participant_); }

dds_entity_t RosNode::topic(const dds_topic_descriptor_t* type, const std::string& ros_topic) {
  const dds_entity_t t = dds_create_topic(participant_, type, ("rt" + ros_topic).c_str(), nullptr, nullptr);
  if (t < 0) throw ConfigError("DDS: cannot create topic " + ros_topic + ": " + dds_strretcode(t));
  return t;
}

dds_entity_t RosNode::reader(const dds_topic_descriptor_t* type, const std::string& ros_topic) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 5);
  const dds_entity_t r = dds_create_reader(participant_, topic(type, ros_topic), qos, nullptr);
  dds_delete_qos(qos);
  if (r < 0) throw ConfigError("DDS: cannot subscribe to " + ros_topic + ": " + dds_strretcode(r));
  return r;
}

dds_entity_t RosNode::writer(const dds_topic_descriptor_t* type, const std::string& ros_topic) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  dds_qset_writer_data_lifecycle(qos, false);
  const dds_entity_t w = dds_create_writer(participant_, topic(type, ros_topic), qos, nullptr);
  dds_delete_qos(qos);
  if (w < 0) throw ConfigError("DDS: cannot publish " + ros_topic + ": " + dds_strretcode(w));
  return w;
}

bool RosNode::wait_for_reader(dds_entity_t writer, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    dds_publication_matched_status_t s;
    if (dds_get_publication_matched_status(writer, &s) == DDS_RETCODE_OK && s.current_count > 0) return true;
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace cellwatch::tools
