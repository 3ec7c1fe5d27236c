// SPDX-License-Identifier: Apache-2.0
#include "bridge/foxglove_server.h"

#include <libwebsockets.h>

#include <cstring>
#include <deque>
#include <nlohmann/json.hpp>

namespace mrm::bridge {

namespace {
constexpr char kSubprotocol[] = "foxglove.websocket.v1";
constexpr uint8_t kOpMessageData = 0x01;
constexpr uint8_t kOpTime = 0x02;
constexpr size_t kMaxClientMessage = 1u << 20;
}  // namespace

struct FoxgloveServer::Client {
  lws* wsi;
  struct Out {
    std::string bytes;  // LWS_PRE headroom, then the message
    bool binary;
  };
  std::deque<Out> out;
  size_t queued = 0;
  std::string rx;                               // a text message in fragments
  std::map<uint32_t, uint32_t> sub_of_channel;  // channel id -> subscription id
  std::map<uint32_t, uint32_t> channel_of_sub;  // subscription id -> channel id
  int errors = 0;
  bool closing = false;
};

FoxgloveServer::FoxgloveServer() = default;

FoxgloveServer::~FoxgloveServer() {
  if (ctx_) lws_context_destroy(ctx_);
}

namespace {
int lws_entry(lws* wsi, lws_callback_reasons reason, void* /*user*/, void* in, size_t len) {
  auto* self = static_cast<FoxgloveServer*>(lws_context_user(lws_get_context(wsi)));
  return self ? self->on_event(wsi, static_cast<int>(reason), in, len) : 0;
}
}  // namespace

bool FoxgloveServer::start(const std::string& host, int port, const std::string& name,
                           std::vector<ChannelInfo> channels, std::function<void()> on_wake,
                           std::string* error) {
  name_ = name;
  channels_ = std::move(channels);
  for (size_t i = 0; i < channels_.size(); ++i) channel_index_[channels_[i].id] = i;
  on_wake_ = std::move(on_wake);
  static const lws_protocols protocols[] = {
      {kSubprotocol, lws_entry, 0, 64 * 1024, 0, nullptr, 0},
      {nullptr, nullptr, 0, 0, 0, nullptr, 0},
  };
  lws_set_log_level(LLL_ERR, nullptr);
  lws_context_creation_info info;
  std::memset(&info, 0, sizeof info);
  info.port = port;
  info.iface = host.empty() ? nullptr : host.c_str();
  info.protocols = protocols;
  info.user = this;
  info.options = LWS_SERVER_OPTION_DISABLE_IPV6;
  ctx_ = lws_create_context(&info);
  if (!ctx_) {
    *error = "cannot listen on " + (host.empty() ? std::string("*") : host) + ":" +
             std::to_string(port) + " (port in use, or no such address)";
    return false;
  }
  lws_vhost* vh = lws_get_vhost_by_name(ctx_, "default");
  port_ = vh ? lws_get_vhost_listen_port(vh) : port;
  return true;
}

void FoxgloveServer::service(int timeout_ms) {
  if (ctx_) lws_service(ctx_, timeout_ms);
}

void FoxgloveServer::wake() {
  if (ctx_) lws_cancel_service(ctx_);
}

bool FoxgloveServer::subscribed(uint32_t channel) const {
  for (const auto& [w, c] : clients_) {
    if (c->sub_of_channel.count(channel)) return true;
  }
  return false;
}

size_t FoxgloveServer::idle_clients() const {
  size_t n = 0;
  for (const auto& [w, c] : clients_) n += c->sub_of_channel.empty();
  return n;
}

void FoxgloveServer::queue(Client* c, std::string msg, bool binary, bool droppable) {
  if (droppable && c->queued + msg.size() > kMaxQueuedBytes) {
    ++counters_.dropped;
    return;
  }
  c->queued += msg.size();
  c->out.push_back({std::move(msg), binary});
  lws_callback_on_writable(c->wsi);
}

namespace {
std::string with_headroom(const std::string& text) {
  std::string s(LWS_PRE, '\0');
  return s + text;
}
void put_le(std::string* s, uint64_t v, int n) {
  for (int i = 0; i < n; ++i) s->push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
}  // namespace

void FoxgloveServer::publish(uint32_t channel, uint64_t timestamp_ns, const std::string& payload) {
  for (auto& [w, c] : clients_) {
    const auto it = c->sub_of_channel.find(channel);
    if (it == c->sub_of_channel.end() || c->closing) continue;
    std::string m(LWS_PRE, '\0');
    m.reserve(LWS_PRE + 13 + payload.size());
    m.push_back(static_cast<char>(kOpMessageData));
    put_le(&m, it->second, 4);
    put_le(&m, timestamp_ns, 8);
    m += payload;
    queue(c.get(), std::move(m), true, true);
  }
}

void FoxgloveServer::time(uint64_t timestamp_ns) {
  for (auto& [w, c] : clients_) {
    std::string m(LWS_PRE, '\0');
    m.push_back(static_cast<char>(kOpTime));
    put_le(&m, timestamp_ns, 8);
    queue(c.get(), std::move(m), true, true);
  }
}

void FoxgloveServer::refuse(Client* c, const std::string& why) {
  ++counters_.client_errors;
  ++c->errors;
  nlohmann::json st = {{"op", "status"}, {"level", 2}, {"message", why}};
  queue(c, with_headroom(st.dump()), false, false);
  if (c->errors >= kMaxClientErrors && !c->closing) {
    c->closing = true;
    ++counters_.closed_for_errors;
  }
}

void FoxgloveServer::on_text(Client* c, const std::string& text) {
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("op") || !j["op"].is_string()) {
    refuse(c, "not a foxglove.websocket.v1 message (a JSON object with an op)");
    return;
  }
  const std::string op = j["op"];
  if (op == "subscribe") {
    const auto& subs = j.value("subscriptions", nlohmann::json());
    if (!subs.is_array() || subs.empty()) {
      refuse(c, "subscribe: no subscriptions (subscribes to nothing)");
      return;
    }
    for (const auto& s : subs) {
      if (!s.is_object() || !s.contains("id") || !s["id"].is_number_unsigned() ||
          !s.contains("channelId") || !s["channelId"].is_number_unsigned()) {
        refuse(c, "subscribe: each subscription needs an id and a channelId (whole numbers)");
        continue;
      }
      const uint32_t id = s["id"], ch = s["channelId"];
      if (!channel_index_.count(ch)) {
        refuse(c, "subscribe: no channel " + std::to_string(ch));
      } else if (c->channel_of_sub.count(id)) {
        refuse(c, "subscribe: subscription id " + std::to_string(id) + " is in use");
      } else if (c->sub_of_channel.count(ch)) {
        refuse(c, "subscribe: channel " + std::to_string(ch) + " is already subscribed");
      } else {
        c->channel_of_sub[id] = ch;
        c->sub_of_channel[ch] = id;
      }
    }
  } else if (op == "unsubscribe") {
    const auto& ids = j.value("subscriptionIds", nlohmann::json());
    if (!ids.is_array()) {
      refuse(c, "unsubscribe: subscriptionIds is not a list");
      return;
    }
    for (const auto& v : ids) {
      const auto it = v.is_number_unsigned() ? c->channel_of_sub.find(v.get<uint32_t>())
                                             : c->channel_of_sub.end();
      if (it == c->channel_of_sub.end()) {
        refuse(c, "unsubscribe: no subscription " + v.dump());
        continue;
      }
      c->sub_of_channel.erase(it->second);
      c->channel_of_sub.erase(it);
    }
  } else {
    refuse(c, "unsupported op '" + op + "' (this server only publishes)");
  }
}

// The queue in one write: each message framed here as RFC 6455 frames it (a
// server's frames are unmasked: FIN + opcode, the length in 7, 16 or 64 bits)
// and the batch sent raw, so a burst costs one system call, not one per
// message (on user-mode Linux a system call is most of a message's cost).
int FoxgloveServer::write_some(Client* c) {
  constexpr size_t kBatchBytes = 256u << 10;
  if (!c->out.empty() && !lws_send_pipe_choked(c->wsi)) {
    std::string batch(LWS_PRE, '\0');
    while (!c->out.empty() && batch.size() < kBatchBytes) {
      Client::Out& o = c->out.front();
      const uint64_t len = o.bytes.size() - LWS_PRE;
      batch.push_back(static_cast<char>(o.binary ? 0x82 : 0x81));
      if (len < 126) {
        batch.push_back(static_cast<char>(len));
      } else if (len <= 0xFFFF) {
        batch.push_back(static_cast<char>(126));
        for (int i = 1; i >= 0; --i) batch.push_back(static_cast<char>((len >> (8 * i)) & 0xFF));
      } else {
        batch.push_back(static_cast<char>(127));
        for (int i = 7; i >= 0; --i) batch.push_back(static_cast<char>((len >> (8 * i)) & 0xFF));
      }
      batch.append(o.bytes, LWS_PRE, std::string::npos);
      if (o.binary && o.bytes[LWS_PRE] == static_cast<char>(kOpMessageData)) ++counters_.sent;
      c->queued -= o.bytes.size();
      c->out.pop_front();
    }
    const size_t n = batch.size() - LWS_PRE;
    auto* p = reinterpret_cast<unsigned char*>(&batch[LWS_PRE]);
    if (lws_write(c->wsi, p, n, LWS_WRITE_RAW) < static_cast<int>(n)) return -1;
  }
  if (c->out.empty() && c->closing) {
    lws_close_reason(c->wsi, LWS_CLOSE_STATUS_POLICY_VIOLATION,
                     reinterpret_cast<unsigned char*>(const_cast<char*>("too many errors")), 15);
    return -1;
  }
  if (!c->out.empty()) lws_callback_on_writable(c->wsi);
  return 0;
}

int FoxgloveServer::on_event(lws* wsi, int reason, void* in, size_t len) {
  switch (reason) {
    case LWS_CALLBACK_FILTER_PROTOCOL_CONNECTION: {
      char proto[128] = {};
      const int n = lws_hdr_copy(wsi, proto, sizeof proto, WSI_TOKEN_PROTOCOL);
      if (n <= 0 || !std::strstr(proto, kSubprotocol)) {
        ++counters_.refused_clients;
        return 1;  // refuses the handshake
      }
      return 0;
    }
    case LWS_CALLBACK_ESTABLISHED: {
      auto c = std::make_unique<Client>();
      c->wsi = wsi;
      Client* cp = c.get();
      clients_[wsi] = std::move(c);
      ++counters_.clients;
      nlohmann::json info = {{"op", "serverInfo"},
                             {"name", name_},
                             {"capabilities", {"time"}},
                             {"supportedEncodings", nlohmann::json::array()},
                             {"metadata", nlohmann::json::object()},
                             {"sessionId", std::to_string(counters_.clients)}};
      queue(cp, with_headroom(info.dump()), false, false);
      nlohmann::json adv = {{"op", "advertise"}, {"channels", nlohmann::json::array()}};
      for (const ChannelInfo& ch : channels_) {
        adv["channels"].push_back({{"id", ch.id},
                                   {"topic", ch.topic},
                                   {"encoding", "json"},
                                   {"schemaName", ch.schema_name},
                                   {"schema", ch.schema},
                                   {"schemaEncoding", "jsonschema"}});
      }
      queue(cp, with_headroom(adv.dump()), false, false);
      return 0;
    }
    case LWS_CALLBACK_RECEIVE: {
      auto it = clients_.find(wsi);
      if (it == clients_.end()) return -1;
      Client* c = it->second.get();
      if (lws_frame_is_binary(wsi)) {
        if (lws_is_final_fragment(wsi)) refuse(c, "binary client messages are not supported");
        return 0;
      }
      if (c->rx.size() + len > kMaxClientMessage) {
        c->rx.clear();
        refuse(c, "message longer than 1 MiB");
        return 0;
      }
      c->rx.append(static_cast<const char*>(in), len);
      if (lws_is_final_fragment(wsi)) {
        std::string text;
        text.swap(c->rx);
        on_text(c, text);
      }
      return 0;
    }
    case LWS_CALLBACK_SERVER_WRITEABLE: {
      auto it = clients_.find(wsi);
      return it == clients_.end() ? -1 : write_some(it->second.get());
    }
    case LWS_CALLBACK_CLOSED:
      clients_.erase(wsi);
      return 0;
    case LWS_CALLBACK_EVENT_WAIT_CANCELLED:
      if (on_wake_) on_wake_();
      return 0;
    default:
      return 0;
  }
}

}  // namespace mrm::bridge
