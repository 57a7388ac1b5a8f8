// What the web console checks of a request (services/host_console/web_request.hpp), alone:
// the body's framing, the path, the platoon query, cookies, an acknowledgement's body.
#include "web_request.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <stdexcept>

namespace fdi::services {
namespace {

httplib::Request WithHeaders(std::initializer_list<std::pair<const char*, const char*>> headers) {
  httplib::Request req;
  for (const auto& [name, value] : headers) req.headers.emplace(name, value);
  return req;
}

TEST(WebRequest, DigitsAreOnlyDigitsUpToTheirSize) {
  EXPECT_TRUE(IsDigits("0", 1));
  EXPECT_TRUE(IsDigits("123456", 6));
  EXPECT_FALSE(IsDigits("1234567", 6));
  for (const char* text : {"", "-1", "+1", " 1", "1 ", "0x1", "1e3"}) {
    EXPECT_FALSE(IsDigits(text, 10)) << text;
  }
}

TEST(WebRequest, FramingIsOneDecimalLengthWithoutTransferEncoding) {
  EXPECT_EQ(MalformedFraming(WithHeaders({})), "");
  EXPECT_EQ(MalformedFraming(WithHeaders({{"Content-Length", "2"}})), "");
  EXPECT_EQ(MalformedFraming(WithHeaders({{"Content-Length", "2"}, {"Content-Length", "2"}})), "");
  EXPECT_EQ(MalformedFraming(WithHeaders({{"Transfer-Encoding", "chunked"}})), "");
  EXPECT_NE(MalformedFraming(WithHeaders({{"Content-Length", "abc"}})).find("'abc'"),
            std::string::npos);
  EXPECT_NE(MalformedFraming(WithHeaders({{"Content-Length", "-1"}})), "");
  EXPECT_NE(MalformedFraming(WithHeaders({{"Content-Length", "a\x01"}})).find("'a?'"),
            std::string::npos)
      << "control characters are not echoed";
  EXPECT_EQ(MalformedFraming(WithHeaders({{"Content-Length", "2"}, {"Content-Length", "3"}})),
            "two different Content-Length headers");
  EXPECT_EQ(
      MalformedFraming(WithHeaders({{"Content-Length", "2"}, {"Transfer-Encoding", "chunked"}})),
      "a request with both Content-Length and Transfer-Encoding");
}

TEST(WebRequest, PathsWithControlCharactersBackslashesOrDotDotAreRefused) {
  for (const char* path : {"/", "/index.html", "/vendor/uplot/uPlot.iife.min.js", "/a..b", "/.x"}) {
    EXPECT_EQ(MalformedPath(path), "") << path;
  }
  EXPECT_NE(MalformedPath(std::string("/index.html\0.js", 15)).find("control"), std::string::npos);
  EXPECT_NE(MalformedPath("/a\x7f").find("control"), std::string::npos);
  EXPECT_NE(MalformedPath("/a\\b").find("'\\'"), std::string::npos);
  for (const char* path : {"/..", "/../x", "/a/../b", "..", "/a/.."}) {
    EXPECT_NE(MalformedPath(path).find("'..'"), std::string::npos) << path;
  }
}

TEST(WebRequest, CookiesAreFoundByExactNameInEveryCookieHeader) {
  const auto req = WithHeaders({{"Cookie", "a=1; fdi_session=abc; b=2"}, {"Cookie", "c=3"}});
  EXPECT_EQ(CookieOf(req, "fdi_session"), "abc");
  EXPECT_EQ(CookieOf(req, "c"), "3");
  EXPECT_EQ(CookieOf(req, "fdi"), "");
  EXPECT_EQ(CookieOf(WithHeaders({}), "a"), "");
}

TEST(WebRequest, APlatoonQueryIsAPlatoonIdAndNothingElse) {
  std::optional<std::uint32_t> platoon;
  httplib::Response res;
  httplib::Request req;
  EXPECT_TRUE(ReadPlatoonQuery(req, res, &platoon));
  EXPECT_FALSE(platoon);
  req.params.emplace("platoon", "4294967295");
  EXPECT_TRUE(ReadPlatoonQuery(req, res, &platoon));
  EXPECT_EQ(platoon, 4294967295u);
  for (const char* bad : {"4294967296", "-1", "x", ""}) {
    httplib::Request r;
    r.params.emplace("platoon", bad);
    httplib::Response refused;
    EXPECT_FALSE(ReadPlatoonQuery(r, refused, &platoon)) << bad;
    EXPECT_EQ(refused.status, 400);
    EXPECT_EQ(nlohmann::json::parse(refused.body)["status"], 400);
  }
  httplib::Request other;
  other.params.emplace("vehicle", "1");
  httplib::Response refused;
  EXPECT_FALSE(ReadPlatoonQuery(other, refused, &platoon));
  EXPECT_NE(refused.body.find("unknown query parameter 'vehicle'"), std::string::npos);
}

TEST(WebRequest, AnAcknowledgementNamesAtMostOneOperator) {
  EXPECT_EQ(OperatorOf(""), std::nullopt);
  EXPECT_EQ(OperatorOf("{}"), std::nullopt);
  EXPECT_EQ(OperatorOf(R"({"operator": "alice"})"), "alice");
  EXPECT_THROW(OperatorOf("[]"), std::invalid_argument);
  EXPECT_THROW(OperatorOf("not json"), std::invalid_argument);
  EXPECT_THROW(OperatorOf(R"({"operator": 1})"), std::invalid_argument);
  EXPECT_THROW(OperatorOf(R"({"operator": ""})"), std::invalid_argument);
  EXPECT_THROW(OperatorOf(R"({"operator": "a\nb"})"), std::invalid_argument);
  EXPECT_THROW(OperatorOf(R"({"operator": ")" + std::string(65, 'a') + "\"}"),
               std::invalid_argument);
}

TEST(WebRequest, ABodyIsALengthOrChunks) {
  EXPECT_FALSE(HasBody(WithHeaders({})));
  EXPECT_FALSE(HasBody(WithHeaders({{"Content-Length", "0"}})));
  EXPECT_TRUE(HasBody(WithHeaders({{"Content-Length", "2"}})));
  EXPECT_TRUE(HasBody(WithHeaders({{"Transfer-Encoding", "chunked"}})));
}

}  // namespace
}  // namespace fdi::services
