#pragma once

#include <chrono>

namespace fdi::services {

/// How the web console shares its worker threads between clients, so that a few slow or idle
/// ones (slowloris: a request sent a byte at a time; connections opened and left silent) cannot
/// keep the others waiting. Defaults: `workers` 0 = the hub's stream limit + 64 (80, made as
/// connections need them); a request — its line, headers and body, and the TLS handshake before
/// a connection's first — must have arrived whole `request_timeout` (5 s) after the connection
/// was accepted or its previous answer was written (waiting, it holds no worker), else the
/// connection is closed (an idle keep-alive connection too); at most `keep_alive_requests` (100)
/// requests per connection; at most `connections_per_address` (24) connections at once from one
/// client address, more are closed at once (0: no limit; the loopback addresses 127.0.0.1 and ::1 —
/// the host's own users, a local reverse proxy — are not limited); an answer's write waits at most
/// `write_timeout` (5 s) for the client to read. The event stream (/api/events) is not cut by
/// `request_timeout`: only its request is.
struct WebLimits {
  int workers = 0;
  std::chrono::milliseconds request_timeout{5000};
  int keep_alive_requests = 100;
  int connections_per_address = 24;
  std::chrono::milliseconds write_timeout{5000};
};

}  // namespace fdi::services
