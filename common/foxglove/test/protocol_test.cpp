// The protocol's messages against the specification's field lists ("JSON messages", "Binary
// messages" of foxglove.websocket.v1): what the server writes is read back as plain JSON and
// bytes at the offsets of the spec's tables; what a client may send is parsed or refused with a
// reason.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bolter/foxglove/protocol.hpp"

namespace fg = bolter::foxglove;
using nlohmann::json;

namespace {

std::string error_of(std::string_view text) {
  const auto r = fg::parse_text(text, 1024);
  const auto* e = std::get_if<fg::ParseError>(&r);
  return e ? e->what : std::string();
}

}  // namespace

TEST(FoxgloveProtocol, ServerInfoOffersClientPublishOnlyWithCdr) {
  const auto on = json::parse(fg::server_info("bolter-bridge", true, "s1"));
  EXPECT_EQ(on["op"], "serverInfo");
  EXPECT_EQ(on["name"], "bolter-bridge");
  EXPECT_EQ(on["capabilities"], json::array({"clientPublish"}));
  EXPECT_EQ(on["supportedEncodings"], json::array({"cdr"}));
  EXPECT_EQ(on["sessionId"], "s1");
  const auto off = json::parse(fg::server_info("b", false, "s2"));
  EXPECT_EQ(off["capabilities"], json::array());
  EXPECT_FALSE(off.contains("supportedEncodings"));
}

TEST(FoxgloveProtocol, AdvertiseCarriesCdrWithTheIdlAsOmgidlSchema) {
  const std::vector<fg::ServerChannel> ch{
      {7, "bolter/joint_state", "bolter::msg::JointState", "module bolter { };"}};
  const auto a = json::parse(fg::advertise(ch));
  ASSERT_EQ(a["op"], "advertise");
  ASSERT_EQ(a["channels"].size(), 1u);
  const auto& c = a["channels"][0];
  EXPECT_EQ(c["id"], 7);
  EXPECT_EQ(c["topic"], "bolter/joint_state");
  EXPECT_EQ(c["encoding"], "cdr");
  EXPECT_EQ(c["schemaName"], "bolter::msg::JointState");
  EXPECT_EQ(c["schema"], "module bolter { };");
  EXPECT_EQ(c["schemaEncoding"], "omgidl");
}

TEST(FoxgloveProtocol, MessageDataIsOpcodeSubscriptionTimestampPayloadLittleEndian) {
  std::vector<std::uint8_t> out;
  const std::vector<std::uint8_t> payload{0xAA, 0xBB};
  fg::message_data(0x01020304u, 0x1122334455667788ull, payload, out);
  // 1 + 4 + 8 + 2 bytes; the spec's table, little-endian.
  const std::vector<std::uint8_t> want{0x01, 0x04, 0x03, 0x02, 0x01, 0x88, 0x77, 0x66,
                                       0x55, 0x44, 0x33, 0x22, 0x11, 0xAA, 0xBB};
  EXPECT_EQ(out, want);
}

TEST(FoxgloveProtocol, StatusReplacesInvalidUtf8InsteadOfThrowing) {
  const auto s = json::parse(fg::status(fg::Level::kError, "bad \xff topic"));
  EXPECT_EQ(s["op"], "status");
  EXPECT_EQ(s["level"], 2);
  EXPECT_NE(s["message"].get<std::string>().find("topic"), std::string::npos);
}

TEST(FoxgloveProtocol, ParsesTheFourClientOps) {
  auto r = fg::parse_text(
      R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":1,"channelId":5}]})",
      1024);
  ASSERT_TRUE(std::holds_alternative<fg::ClientOp>(r));
  const auto& s = std::get<fg::Subscribe>(std::get<fg::ClientOp>(r));
  ASSERT_EQ(s.subscriptions.size(), 2u);
  EXPECT_EQ(s.subscriptions[1], std::make_pair(1u, 5u));

  r = fg::parse_text(R"({"op":"unsubscribe","subscriptionIds":[0,1]})", 1024);
  EXPECT_EQ(std::get<fg::Unsubscribe>(std::get<fg::ClientOp>(r)).subscription_ids,
            (std::vector<std::uint32_t>{0, 1}));

  r = fg::parse_text(
      R"({"op":"advertise","channels":[{"id":2,"topic":"bolter/goal","encoding":"cdr","schemaName":"bolter::msg::OperatorGoal"}]})",
      1024);
  const auto& a = std::get<fg::ClientAdvertise>(std::get<fg::ClientOp>(r));
  ASSERT_EQ(a.channels.size(), 1u);
  EXPECT_EQ(a.channels[0].topic, "bolter/goal");
  EXPECT_EQ(a.channels[0].schema_name, "bolter::msg::OperatorGoal");

  r = fg::parse_text(R"({"op":"unadvertise","channelIds":[2]})", 1024);
  EXPECT_EQ(std::get<fg::ClientUnadvertise>(std::get<fg::ClientOp>(r)).channel_ids,
            (std::vector<std::uint32_t>{2}));
}

TEST(FoxgloveProtocol, RefusesMalformedTextNamingTheProblem) {
  EXPECT_EQ(error_of("{not json"), "text message is not valid JSON");
  EXPECT_EQ(error_of("[1,2]"), "a text message must be a JSON object");
  EXPECT_EQ(error_of(R"({"subscriptions":[]})"), "'op' is missing");
  EXPECT_NE(error_of(R"({"op":"getParameters"})").find("'getParameters' is not one"),
            std::string::npos);
  EXPECT_EQ(error_of(R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})"),
            "'id' -1 is beyond uint32");
  EXPECT_EQ(error_of(R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})"),
            "'id' 4294967296 is beyond uint32");
  EXPECT_EQ(error_of(R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":1}]})"),
            "'id' must be a whole number");
  EXPECT_EQ(error_of(R"({"op":"subscribe","subscriptions":{}})"),
            "'subscriptions' must be an array");
  EXPECT_EQ(error_of(R"({"op":"advertise","channels":[{"id":1,"topic":3,"encoding":"cdr"}]})"),
            "'topic' must be a string");
  const std::string big(2000, ' ');
  EXPECT_EQ(error_of(big), "text message of 2000 bytes is over the limit of 1024");
}

TEST(FoxgloveProtocol, ParsesClientMessageDataAndRefusesOtherBinaryFrames) {
  const std::vector<std::uint8_t> frame{0x01, 0x02, 0x00, 0x00, 0x00, 9, 8, 7};
  const auto r = fg::parse_binary(frame, 64);
  ASSERT_TRUE(std::holds_alternative<fg::ClientData>(r));
  const auto& d = std::get<fg::ClientData>(r);
  EXPECT_EQ(d.channel_id, 2u);
  EXPECT_EQ(std::vector<std::uint8_t>(d.payload.begin(), d.payload.end()),
            (std::vector<std::uint8_t>{9, 8, 7}));
  auto err = [](std::vector<std::uint8_t> f) {
    const auto x = fg::parse_binary(f, 64);
    return std::get<fg::ParseError>(x).what;
  };
  EXPECT_EQ(err({}), "empty binary message");
  EXPECT_EQ(err({0x02, 0, 0, 0, 0}), "binary opcode 0x02 is not Client Message Data (0x01)");
  EXPECT_EQ(err({0x01, 0, 0}), "Client Message Data shorter than its channel id");
  EXPECT_EQ(err(std::vector<std::uint8_t>(65, 1)),
            "binary message of 65 bytes is over the limit of 64");
}
