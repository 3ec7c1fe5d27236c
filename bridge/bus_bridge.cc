// SPDX-License-Identifier: Apache-2.0
#include "bridge/bus_bridge.h"

#include <poll.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <nlohmann/json.hpp>

#include "mcap/mcap_writer.h"
#include "trace/wire_json.h"

namespace mrm::bridge {

namespace {
int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
int64_t realtime_ns() {
  timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}
constexpr char kStatusSchema[] =
    R"({"title":"mrm.BridgeStatus","description":"What the bridge sees, twice a second",)"
    R"("type":"object","properties":{)"
    R"("frames":{"type":"integer","minimum":0},"decoded":{"type":"integer","minimum":0},)"
    R"("refused":{"type":"object","additionalProperties":{"type":"integer","minimum":0},)"
    R"("description":"frames not decoded, by reason"},)"
    R"("drops":{"type":"integer","minimum":0,"description":"every message lost: queue + )"
    R"(kernel + client queues"},)"
    R"("queue_drops":{"type":"integer","minimum":0},"kernel_drops":{"type":"integer","minimum":0},)"
    R"("client_drops":{"type":"integer","minimum":0},"sent":{"type":"integer","minimum":0},)"
    R"("clients":{"type":"integer","minimum":0},"idle_clients":{"type":"integer","minimum":0},)"
    R"("refused_clients":{"type":"integer","minimum":0},)"
    R"("client_errors":{"type":"integer","minimum":0},)"
    R"("closed_clients":{"type":"integer","minimum":0,"description":"closed for errors"},)"
    R"("bus_quiet":{"type":"boolean"},"quiet_for_s":{"type":"number","minimum":0},)"
    R"("joints":{"type":"array","items":{"type":"object","properties":{)"
    R"("node":{"type":"integer","minimum":1,"maximum":63},"silent":{"type":"boolean"},)"
    R"("silent_for_s":{"type":"number","minimum":0}},)"
    R"("required":["node","silent","silent_for_s"],"additionalProperties":false}}},)"
    R"("required":["frames","decoded","refused","drops","queue_drops","kernel_drops",)"
    R"("client_drops","sent","clients","idle_clients","refused_clients","client_errors",)"
    R"("closed_clients",)"
    R"("bus_quiet","quiet_for_s","joints"],"additionalProperties":false})";
}  // namespace

BusBridge::BusBridge() = default;

BusBridge::~BusBridge() {
  stop_reader_ = true;
  if (reader_.joinable()) reader_.join();
}

bool BusBridge::start(const BridgeSpec& spec, std::string* error) {
  spec_ = spec;
  SocketCanOptions opt;
  opt.fd_frames = spec.arm->bus.format == wire::BusFormat::kFd;
  opt.rcvbuf_bytes = 4 << 20;  // a bridge descheduled for a while loses nothing
  if (!config::open_arm_ports(*spec.arm, spec.can, opt, &ports_, error)) return false;

  std::vector<ChannelInfo> channels;
  auto add = [&](const std::string& topic, const std::string& schema_name,
                 const std::string& schema) {
    const auto id = static_cast<uint32_t>(channels.size() + 1);
    channels.push_back({id, topic, schema_name, schema});
    return id;
  };
  raw_channel_ = add(trace::kRawTopic, trace::kRawSchemaName, trace::raw_frame_schema());
  status_channel_ = add("/bridge/status", "mrm.BridgeStatus", kStatusSchema);
  const auto& kinds = trace::wire_kinds();
  for (size_t k = 0; k < kinds.size(); ++k) {
    if (kinds[k].msg->per_node) continue;
    channel_of_[{static_cast<int>(k), 0}] =
        add(trace::wire_topic(kinds[k], 0), kinds[k].schema_name, kinds[k].schema);
  }
  for (int node = 1; node <= spec.arm->n(); ++node) {
    for (size_t k = 0; k < kinds.size(); ++k) {
      if (!kinds[k].msg->per_node) continue;
      const auto n = static_cast<uint8_t>(node);
      channel_of_[{static_cast<int>(k), n}] =
          add(trace::wire_topic(kinds[k], n), kinds[k].schema_name, kinds[k].schema);
    }
  }
  if (spec.situation) {
    shadow_ = std::make_unique<trace::ShadowJoints>(*spec.arm, *spec.situation, spec.controller);
    shadow_channel_.assign(64, 0);
    for (int node = 1; node <= spec.arm->n(); ++node) {
      shadow_channel_[node] = add("/joint" + std::to_string(node) + "/" + trace::kShadowKind,
                                  trace::kShadowSchemaName, trace::ShadowJoints::schema());
    }
  }
  if (!spec.mcap_path.empty()) {
    mcap_ = std::make_unique<mcap::Writer>();
    if (!mcap_->open(spec.mcap_path, mcap::WriterOptions{}, error)) return false;
    std::map<std::string, uint16_t> schema_ids;
    mcap_channel_.assign(channels.size() + 1, 0);
    for (const ChannelInfo& ch : channels) {
      uint16_t& sid = schema_ids[ch.schema_name];
      if (sid == 0) sid = mcap_->add_schema(ch.schema_name, "jsonschema", ch.schema);
      mcap_channel_[ch.id] = mcap_->add_channel(sid, ch.topic, "json");
    }
  }
  last_seen_ns_.assign(64, 0);
  silent_.assign(64, false);
  started_ns_ = steady_ns();
  last_frame_ns_ = started_ns_;
  if (!server_.start(
          spec.host, spec.port, "mrm-bridge " + spec.arm->name, std::move(channels),
          [this] { drain(); }, error)) {
    return false;
  }
  reader_ = std::thread([this] { read_loop(); });
  return true;
}

// Off the sockets as fast as they come. The server thread is woken at most
// every kWakeNs with what came (each wake-up costs system calls on both
// threads; a plot does not need the frames sooner), and at least every
// 100 ms, so the status goes out on a quiet bus too.
void BusBridge::read_loop() {
  constexpr int64_t kWakeNs = 5'000'000;
  std::vector<pollfd> fds;
  for (const auto& s : ports_.sockets) fds.push_back({s->fd(), POLLIN, 0});
  RxFrame batch[64];
  int64_t last_wake = 0;
  bool unsent = false;
  while (!stop_reader_) {
    const int r = poll(fds.data(), fds.size(), unsent ? 5 : 100);
    for (size_t b = 0; r > 0 && b < fds.size(); ++b) {
      if (!(fds[b].revents & POLLIN)) continue;
      size_t n = 0;
      ports_.sockets[b]->hrt_receive_burst(batch, 64, &n, 0);
      std::lock_guard<std::mutex> lock(mu_);
      for (size_t i = 0; i < n; ++i) {
        if (queue_.size() >= kQueueFrames) {
          ++queue_drops_;
        } else {
          queue_.push_back({batch[i], static_cast<uint8_t>(b)});
        }
      }
      unsent = unsent || n > 0;
    }
    const int64_t now = steady_ns();
    if (r <= 0 || now - last_wake >= kWakeNs) {
      server_.wake();
      last_wake = now;
      unsent = false;
    }
  }
}

void BusBridge::drain() {
  std::vector<Pending> got;
  {
    std::lock_guard<std::mutex> lock(mu_);
    got.swap(queue_);
    counters_.queue_drops = queue_drops_;
  }
  for (const Pending& p : got) handle(p);
  const int64_t now = steady_ns();
  if (now >= next_status_ns_) {
    next_status_ns_ = now + static_cast<int64_t>(spec_.status_period_s * 1e9);
    publish_status(now);
  }
}

void BusBridge::handle(const Pending& p) {
  ++counters_.frames;
  const int64_t now = steady_ns();
  last_frame_ns_ = now;
  const trace::FrameVerdict v = decoder_.decode(p.rx.frame, nullptr, 0);
  const auto t = static_cast<uint64_t>(p.rx.timestamp_ns > 0 ? p.rx.timestamp_ns : realtime_ns());
  if (mcap_ || server_.subscribed(raw_channel_)) {
    emit(raw_channel_, t, trace::raw_frame_json(p.rx.frame, ports_.interfaces[p.bus], v));
  }
  if (shadow_) {
    shadow_out_.clear();
    shadow_->feed(p.rx.frame, &shadow_out_);
    for (const auto& m : shadow_out_) emit(shadow_channel_[m.node], t, m.json);
  }
  std::string json;
  const int kind = trace::wire_json(p.rx.frame, v, &json);
  if (kind < 0) {
    ++counters_.refused[trace::to_string(v.issue)];
    return;
  }
  const auto it = channel_of_.find({kind, v.kind.node});
  if (it == channel_of_.end()) {
    ++counters_.refused["node not in the arm"];
    return;
  }
  ++counters_.decoded;
  last_seen_ns_[v.kind.node] = now;
  emit(it->second, t, json);
}

void BusBridge::emit(uint32_t channel, uint64_t t, const std::string& json) {
  server_.publish(channel, t, json);
  if (mcap_) mcap_->add_message(mcap_channel_[channel], t, t, json.data(), json.size());
}

BridgeCounters BusBridge::counters() const {
  BridgeCounters c = counters_;
  std::lock_guard<std::mutex> lock(mu_);
  c.queue_drops = queue_drops_;
  c.kernel_drops = 0;
  for (const auto& s : ports_.sockets) c.kernel_drops += s->counters().rx_overflow;
  return c;
}

uint64_t BusBridge::drops() const {
  const BridgeCounters c = counters();
  return c.queue_drops + c.kernel_drops + server_.counters().dropped;
}

std::string BusBridge::status_json() const {
  const BridgeCounters c = counters();
  const ServerCounters& s = server_.counters();
  const int64_t now = steady_ns();
  nlohmann::json j = {{"frames", c.frames},
                      {"decoded", c.decoded},
                      {"refused", c.refused},
                      {"drops", c.queue_drops + c.kernel_drops + s.dropped},
                      {"queue_drops", c.queue_drops},
                      {"kernel_drops", c.kernel_drops},
                      {"client_drops", s.dropped},
                      {"sent", s.sent},
                      {"clients", server_.connected()},
                      {"idle_clients", server_.idle_clients()},
                      {"refused_clients", s.refused_clients},
                      {"client_errors", s.client_errors},
                      {"closed_clients", s.closed_for_errors},
                      {"bus_quiet", quiet_},
                      {"quiet_for_s", quiet_ ? (now - last_frame_ns_) * 1e-9 : 0.0},
                      {"joints", nlohmann::json::array()}};
  for (int node = 1; node <= spec_.arm->n(); ++node) {
    const int64_t seen = last_seen_ns_[node] ? last_seen_ns_[node] : started_ns_;
    j["joints"].push_back({{"node", node},
                           {"silent", static_cast<bool>(silent_[node])},
                           {"silent_for_s", silent_[node] ? (now - seen) * 1e-9 : 0.0}});
  }
  return j.dump();
}

// Quiet bus and silent joints are noticed here, said on stderr once per
// change, and in every status message.
void BusBridge::publish_status(int64_t now) {
  const auto after = static_cast<int64_t>(spec_.silent_after_s * 1e9);
  const bool quiet = now - last_frame_ns_ > after;
  if (quiet != quiet_) {
    std::fprintf(stderr, "mrm-bridge: the bus is %s\n", quiet ? "quiet" : "talking again");
    quiet_periods_ += quiet;
  }
  quiet_ = quiet;
  for (int node = 1; node <= spec_.arm->n(); ++node) {
    const int64_t seen = last_seen_ns_[node] ? last_seen_ns_[node] : started_ns_;
    const bool silent = now - seen > after;
    if (silent != silent_[node]) {
      std::fprintf(stderr, "mrm-bridge: joint %d is %s\n", node, silent ? "silent" : "back");
      silent_events_ += silent;
    }
    silent_[node] = silent;
  }
  const std::string j = status_json();
  emit(status_channel_, static_cast<uint64_t>(realtime_ns()), j);
  server_.time(static_cast<uint64_t>(realtime_ns()));
}

void BusBridge::run(const std::atomic<bool>* stop) {
  while (!*stop) server_.service(100);
  drain();
  stop_reader_ = true;
  if (reader_.joinable()) reader_.join();
  drain();
}

bool BusBridge::close_recording(std::string* error) {
  if (!mcap_) return true;
  const bool ok = mcap_->close(error);
  mcap_.reset();
  return ok;
}

}  // namespace mrm::bridge
