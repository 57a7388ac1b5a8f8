#pragma once

// What the web console checks of a request before and while it serves it (web/API.md): the
// framing of its body, its path, its query, its cookies, an acknowledgement's body. Each
// refusal says what is wrong.

#include <httplib.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace fdi::services {

inline constexpr char kJsonType[] = "application/json";

/// Whether `text` is 1 to `max_size` decimal digits and nothing else (no sign, no space).
bool IsDigits(const std::string& text, std::size_t max_size);

/// The answer is the API's JSON error (ErrorJson) with `status`.
void SetError(httplib::Response& res, int status, const std::string& message);

/// The `platoon` query of /api/state and /api/events (the only one they take): `*platoon` set
/// from it, or left empty without one. False (and a 400 set) for another parameter or a value
/// that is not a platoon id (0 .. 2^32 - 1).
bool ReadPlatoonQuery(const httplib::Request& req, httplib::Response& res,
                      std::optional<std::uint32_t>* platoon);

/// The operator named in an acknowledgement's body ({"operator": "..."}, optional).
/// @throws std::invalid_argument saying what is wrong with the body.
std::optional<std::string> OperatorOf(const std::string& body);

/// Whether a request carries a body (a length, or chunks).
bool HasBody(const httplib::Request& req);

/// The value of cookie `name` in the request's Cookie headers, or "".
std::string CookieOf(const httplib::Request& req, const std::string& name);

/// What a request's framing gets wrong, or "". httplib reads Content-Length with strtoull, so
/// "abc" was a body of 0 bytes and "-1" one of 2^64 - 1: a length must be one decimal number,
/// the same in every Content-Length header, and not beside a Transfer-Encoding (two framings
/// of one body are how requests are smuggled).
std::string MalformedFraming(const httplib::Request& req);

/// What makes a path one that no page may be served for, or "". httplib decodes the path
/// before looking for the file and opens the file by its C string, so /index.html%00.js was
/// index.html, served as JavaScript; `..` may not climb out of the web root, but no page needs
/// it either.
std::string MalformedPath(const std::string& path);

}  // namespace fdi::services
