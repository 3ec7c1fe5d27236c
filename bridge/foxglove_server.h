// SPDX-License-Identifier: Apache-2.0
// A server of the Foxglove WebSocket protocol (foxglove.websocket.v1,
// https://github.com/foxglove/ws-protocol) on libwebsockets: on connect it
// sends serverInfo (capability "time") and advertises every channel (JSON
// encoding, JSON Schema); a client subscribes and unsubscribes; publish()
// sends binary messageData (opcode 1, subscription id, timestamp, payload) to
// every subscriber, time() the server's time (opcode 2).
//
// A client is refused when it does not ask for the subprotocol; a message it
// sends that is not a valid subscribe / unsubscribe (not JSON, an unknown op,
// a subscription to no channel or to an unknown one, binary data) gets a
// status error and is counted, and after kMaxClientErrors of them the client
// is closed; the others are served on. Each client has a bounded queue: when
// a slow client's queue is full its messages are dropped and counted.
//
// Single-threaded: every call but wake() from the thread that calls service().
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

struct lws;
struct lws_context;
struct lws_vhost;

namespace mrm::bridge {

struct ChannelInfo {
  uint32_t id;
  std::string topic, schema_name, schema;  // JSON Schema text; messages are JSON
};

struct ServerCounters {
  uint64_t clients = 0;            // connections served (ever)
  uint64_t refused_clients = 0;    // handshakes without foxglove.websocket.v1
  uint64_t client_errors = 0;      // messages refused (garbage, bad subscriptions)
  uint64_t closed_for_errors = 0;  // clients closed after kMaxClientErrors
  uint64_t sent = 0;               // messageData sent
  uint64_t dropped = 0;            // messageData dropped: a client's queue was full
};

class FoxgloveServer {
 public:
  static constexpr int kMaxClientErrors = 16;
  static constexpr size_t kMaxQueuedBytes = 64u << 20;  // per client

  FoxgloveServer();
  ~FoxgloveServer();
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  // Listens on host:port (port 0: any free one, see port()). on_wake runs in
  // service() after another thread's wake().
  bool start(const std::string& host, int port, const std::string& name,
             std::vector<ChannelInfo> channels, std::function<void()> on_wake, std::string* error);
  int port() const { return port_; }
  void service(int timeout_ms);
  void wake();  // thread-safe

  bool subscribed(uint32_t channel) const;
  void publish(uint32_t channel, uint64_t timestamp_ns, const std::string& payload);
  void time(uint64_t timestamp_ns);

  const ServerCounters& counters() const { return counters_; }
  size_t connected() const { return clients_.size(); }
  size_t idle_clients() const;  // connected with no subscription

  // libwebsockets' callback lands here (not for callers).
  int on_event(lws* wsi, int reason, void* in, size_t len);

 private:
  struct Client;
  void on_text(Client* c, const std::string& text);
  void refuse(Client* c, const std::string& why);
  void queue(Client* c, std::string msg, bool binary, bool droppable);
  int write_some(Client* c);

  lws_context* ctx_ = nullptr;
  int port_ = 0;
  std::string name_;
  std::vector<ChannelInfo> channels_;
  std::map<uint32_t, size_t> channel_index_;
  std::function<void()> on_wake_;
  std::map<lws*, std::unique_ptr<Client>> clients_;
  ServerCounters counters_;
};

}  // namespace mrm::bridge
