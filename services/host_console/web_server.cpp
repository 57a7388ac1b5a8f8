#include "web_server.hpp"

#include <arpa/inet.h>
#include <openssl/ssl.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <vector>

#include "fdi/common/error.hpp"
#include "tls_files.hpp"
#include "web_connections.hpp"
#include "web_routes.hpp"

namespace fdi::services {

namespace {

constexpr std::size_t kMaxBodyBytes = 64 * 1024;

struct FreeTlsContext {
  void operator()(SSL_CTX* ctx) const { SSL_CTX_free(ctx); }
};
using TlsContext = std::unique_ptr<SSL_CTX, FreeTlsContext>;

// The server's TLS (null without a certificate): TLS 1.2 at least, no compression nor
// renegotiation, the key without a passphrase.
TlsContext MakeTlsContext(const WebServerOptions& o) {
  if (o.tls_cert.empty()) return nullptr;
  const TlsCertificateInfo cert = CheckTlsFiles(o.tls_cert, o.tls_key);
  spdlog::info("web: TLS certificate {} ({}, valid until {})", o.tls_cert, cert.subject,
               cert.not_after);
  TlsContext ctx(SSL_CTX_new(TLS_server_method()));
  bool taken = ctx && SSL_CTX_set_min_proto_version(ctx.get(), TLS1_2_VERSION) == 1;
  if (taken) {
    SSL_CTX_set_options(ctx.get(), SSL_OP_NO_COMPRESSION | SSL_OP_NO_RENEGOTIATION);
    SSL_CTX_set_default_passwd_cb(ctx.get(), [](char*, int, int, void*) { return 0; });
    taken = SSL_CTX_use_certificate_chain_file(ctx.get(), o.tls_cert.c_str()) == 1 &&
            SSL_CTX_use_PrivateKey_file(ctx.get(), o.tls_key.c_str(), SSL_FILETYPE_PEM) == 1 &&
            SSL_CTX_check_private_key(ctx.get()) == 1;
  }
  if (!taken) {
    throw WebError("web: OpenSSL did not take " + o.tls_cert + " and " + o.tls_key +
                   " (checked before, so changed since?)");
  }
  return ctx;
}

// The checks that need no server, before one is made.
const WebServerOptions& Checked(const WebServerOptions& options) {
  CheckWebExposure(options);
  namespace fs = std::filesystem;
  const fs::path root(options.web_root);
  if (!fs::is_regular_file(root / "public" / "index.html")) {
    throw WebError("the web console's page is not at " + (root / "public/index.html").string() +
                   " (--web-root names the folder that holds public/; --no-web runs without it)");
  }
  return options;
}

}  // namespace

bool IsLoopbackAddress(const std::string& address) {
  if (address == "localhost") return true;
  in_addr v4{};
  if (inet_pton(AF_INET, address.c_str(), &v4) == 1) {
    return (ntohl(v4.s_addr) >> 24) == 127;  // 127.0.0.0/8
  }
  in6_addr v6{};
  return inet_pton(AF_INET6, address.c_str(), &v6) == 1 && IN6_IS_ADDR_LOOPBACK(&v6);
}

void CheckWebExposure(const WebServerOptions& o) {
  if (o.tls_cert.empty() != o.tls_key.empty()) {
    throw InvalidArgument(o.tls_cert.empty() ? "--tls-key needs --tls-cert (the certificate)"
                                             : "--tls-cert needs --tls-key (its private key)");
  }
  if (IsLoopbackAddress(o.address)) return;
  std::vector<std::string> missing;
  if (o.tls_cert.empty()) missing.push_back("TLS (--tls-cert FILE --tls-key FILE)");
  if (o.users_file.empty()) missing.push_back("a login (--users FILE, see host_console user add)");
  if (missing.empty()) return;
  std::string what = missing[0];
  if (missing.size() > 1) what += " and " + missing[1];
  throw InvalidArgument("--http-address " + o.address +
                        " is beyond loopback, where the web console needs TLS and a login; "
                        "missing: " +
                        what);
}

struct WebServer::Impl {
  WebServerOptions options;
  WebHub* hub;
  TlsContext tls;
  std::unique_ptr<WebLogin> login;  // null: no login (loopback without --users)
  WebRoutes routes;
  HttpRouter router;
  std::unique_ptr<WebConnections> connections;

  Impl(const WebServerOptions& o, WebHub* h)
      : options(o),
        hub(h),
        tls(MakeTlsContext(o)),
        login(o.users_file.empty() ? nullptr : std::make_unique<WebLogin>(o.users_file, o.login)),
        routes(o, h, login.get()) {}
};

WebServer::WebServer(const WebServerOptions& options, WebHub* hub)
    : impl_(std::make_unique<Impl>(Checked(options), hub)) {
  namespace fs = std::filesystem;
  const fs::path root(options.web_root);
  const fs::path uplot = root / "node_modules" / "uplot" / "dist";
  if (!fs::is_regular_file(uplot / "uPlot.iife.min.js")) {
    spdlog::warn(
        "web: uPlot is not installed at {}: the page will have no plots (run "
        "deploy/setup.sh, which runs npm ci in {})",
        uplot.string(), root.string());
  }
  HttpRouter& r = impl_->router;
  const WebLimits& limits = options.limits;
  // What the answers' Keep-Alive header says (WebConnections enforces it).
  const auto seconds = [](std::chrono::milliseconds ms) {
    return static_cast<time_t>(std::max<long long>(1, (ms.count() + 999) / 1000));
  };
  r.set_keep_alive_timeout(seconds(limits.request_timeout));
  r.set_keep_alive_max_count(static_cast<size_t>(std::max(1, limits.keep_alive_requests)));
  r.set_payload_max_length(kMaxBodyBytes);
  r.set_mount_point("/", (root / "public").string(), {{"Cache-Control", "no-cache"}});
  r.set_mount_point("/vendor/uplot", uplot.string());
  impl_->routes.Install(r);
  // Every answer: no framing by another site's page (a click on a hidden Acknowledge).
  r.set_default_headers({{"X-Frame-Options", "DENY"}, {"X-Content-Type-Options", "nosniff"}});
  if (!IsLoopbackAddress(options.address)) {
    spdlog::info("web: listening on {} (beyond loopback) with TLS and a login", options.address);
  }
  if (impl_->login) {
    spdlog::info("web: login required: {} operator account(s) in {}", impl_->login->accounts(),
                 options.users_file);
  }
  // Room for every live stream and many ordinary requests beside them; a request's worker is
  // back within WebLimits::request_timeout whatever its client does (WebConnections).
  const int workers = limits.workers > 0 ? limits.workers : hub->max_streams() + 64;
  try {
    impl_->connections =
        std::make_unique<WebConnections>(options.address, options.port, limits,
                                         static_cast<std::size_t>(workers), impl_->tls.get(), &r);
  } catch (const ListenError& e) {
    throw WebError("web: cannot listen on " + options.address + ":" + std::to_string(options.port) +
                   " (" + e.what() +
                   "); choose another --http-port or --http-address, or --no-web");
  }
  impl_->routes.set_port(impl_->connections->port());
}

WebServer::~WebServer() {
  impl_->hub->CloseAll();
  impl_->connections->Stop();
}

std::string WebServer::ServeBytes(const std::string& bytes, const std::string& remote_addr) {
  return fdi::services::ServeBytes(impl_->router, bytes, remote_addr, port(),
                                   impl_->options.limits.keep_alive_requests);
}

int WebServer::port() const { return impl_->connections->port(); }

bool WebServer::tls() const { return !impl_->options.tls_cert.empty(); }

bool WebServer::login_required() const { return impl_->login != nullptr; }

std::string WebServer::url() const {
  const std::string& a = impl_->options.address;
  const std::string host = a.find(':') != std::string::npos ? "[" + a + "]" : a;
  return (tls() ? "https://" : "http://") + host + ":" + std::to_string(port()) + "/";
}

}  // namespace fdi::services
