#include "web_request.hpp"

#include <algorithm>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "web_json.hpp"

namespace fdi::services {

bool IsDigits(const std::string& text, std::size_t max_size) {
  return !text.empty() && text.size() <= max_size &&
         std::all_of(text.begin(), text.end(),
                     [](unsigned char c) { return c >= '0' && c <= '9'; });
}

void SetError(httplib::Response& res, int status, const std::string& message) {
  res.status = status;
  res.set_content(ErrorJson(status, message), kJsonType);
}

bool ReadPlatoonQuery(const httplib::Request& req, httplib::Response& res,
                      std::optional<std::uint32_t>* platoon) {
  for (const auto& [name, value] : req.params) {
    if (name != "platoon") {
      SetError(res, 400, "unknown query parameter '" + name.substr(0, 64) + "' (platoon)");
      return false;
    }
  }
  if (!req.has_param("platoon")) return true;
  const std::string text = req.get_param_value("platoon");
  if (!IsDigits(text, 10) || std::stoull(text) > std::numeric_limits<std::uint32_t>::max()) {
    SetError(res, 400,
             "platoon '" + text.substr(0, 32) + "': expected a platoon id, an integer in 0.." +
                 std::to_string(std::numeric_limits<std::uint32_t>::max()));
    return false;
  }
  *platoon = static_cast<std::uint32_t>(std::stoull(text));
  return true;
}

std::optional<std::string> OperatorOf(const std::string& body) {
  if (body.empty()) return std::nullopt;
  const nlohmann::json j = nlohmann::json::parse(body, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    throw std::invalid_argument(
        "the body is not a JSON object (expected {\"operator\": \"name\"})");
  }
  if (!j.contains("operator")) return std::nullopt;
  if (!j["operator"].is_string()) throw std::invalid_argument("\"operator\" is not a string");
  const std::string name = j["operator"].get<std::string>();
  if (name.empty() || name.size() > 64) {
    throw std::invalid_argument("\"operator\" must have 1 to 64 characters");
  }
  for (unsigned char ch : name) {
    if (ch < 0x20 || ch == 0x7f) throw std::invalid_argument("\"operator\" has control characters");
  }
  return name;
}

bool HasBody(const httplib::Request& req) {
  const std::string length = req.get_header_value("Content-Length");
  return (!length.empty() && length != "0") || req.has_header("Transfer-Encoding");
}

std::string CookieOf(const httplib::Request& req, const std::string& name) {
  const auto range = req.headers.equal_range("Cookie");
  for (auto it = range.first; it != range.second; ++it) {
    std::stringstream in(it->second);
    for (std::string pair; std::getline(in, pair, ';');) {
      const auto start = pair.find_first_not_of(' ');
      if (start == std::string::npos) continue;
      const auto eq = pair.find('=', start);
      if (eq != std::string::npos && pair.compare(start, eq - start, name) == 0) {
        return pair.substr(eq + 1);
      }
    }
  }
  return "";
}

std::string MalformedFraming(const httplib::Request& req) {
  std::optional<std::string> length;
  const auto range = req.headers.equal_range("Content-Length");
  for (auto it = range.first; it != range.second; ++it) {
    const std::string& v = it->second;
    if (!IsDigits(v, 18)) {
      std::string shown = v.substr(0, 32);
      for (char& ch : shown) {
        if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ch = '?';
      }
      return "malformed Content-Length '" + shown +
             "': expected the body's size in bytes, in digits";
    }
    if (length && *length != v) return "two different Content-Length headers";
    length = v;
  }
  if (length && req.has_header("Transfer-Encoding")) {
    return "a request with both Content-Length and Transfer-Encoding";
  }
  return "";
}

std::string MalformedPath(const std::string& path) {
  for (unsigned char c : path) {
    if (c < 0x20 || c == 0x7f) return "a path with a control character (such as %00)";
  }
  if (path.find('\\') != std::string::npos) return "a path with '\\'";
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t end = std::min(path.find('/', start), path.size());
    if (path.compare(start, end - start, "..") == 0) return "a path with a '..' segment";
    start = end + 1;
  }
  return "";
}

}  // namespace fdi::services
