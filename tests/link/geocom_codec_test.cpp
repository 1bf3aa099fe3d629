// GeoCOM's framing: every reply shape, bad replies, the line assembler, return codes,
// the procedures' names and the precision classes' accuracies.

#include "link/geocom_codec.hpp"

#include <array>
#include <string>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "link/geocom_return_codes.hpp"
#include "link/geocom_rpc.hpp"
#include "link/station_faults.hpp"
#include "link/total_station.hpp"

namespace gyrod::link::geocom {
namespace {

TEST(GeocomCodec, RequestsCarryProcedureTransactionAndArguments) {
  const std::array<std::string, 1> one{"1"};
  EXPECT_EQ(encode_request(2107, 3, one), "%R1Q,2107,3:1\r\n");
  EXPECT_EQ(encode_request(0, 0, {}), "%R1Q,0:\r\n");
  const std::array<std::string, 2> two{encode_double(0.001), encode_double(0.0)};
  EXPECT_EQ(encode_request(6004, 7, two, /*leading_lf=*/true), "\n%R1Q,6004,7:0.001,0.0\r\n");
}

TEST(GeocomCodec, RequestsRoundTripThroughTheInstrumentsParser) {
  const std::array<std::string, 3> args{"5000", "1", "\"a,b\""};
  const ParsedRequest p = parse_request("%R1Q,2108,5:5000,1,\"a,b\"");
  ASSERT_TRUE(p.request) << p.problem;
  EXPECT_EQ(p.request->rpc, 2108u);
  EXPECT_EQ(p.request->transaction, 5u);
  EXPECT_EQ(p.request->args, std::vector<std::string>(args.begin(), args.end()));
  EXPECT_FALSE(parse_request("%R1P,0,0:0").request);
  EXPECT_FALSE(parse_request("%R1Q,abc:").request);
  EXPECT_FALSE(parse_request("%R1Q,2107").request);
}

TEST(GeocomCodec, ParsesEveryReplyShape) {
  // Return code only.
  ParsedReply r = parse_reply("%R1P,0,0:0");
  ASSERT_TRUE(r.reply) << r.problem;
  EXPECT_EQ(r.reply->com_rc, 0u);
  EXPECT_EQ(r.reply->rc, 0u);
  EXPECT_TRUE(r.reply->values.empty());
  // Doubles (TMC_GetAngle5).
  r = parse_reply("%R1P,0,3:0,4.817889999999,1.570796326795");
  ASSERT_TRUE(r.reply) << r.problem;
  EXPECT_EQ(r.reply->transaction, 3u);
  ASSERT_EQ(r.reply->values.size(), 2u);
  EXPECT_DOUBLE_EQ(*parse_double(r.reply->values[0]), 4.817889999999);
  // A warning code with values.
  r = parse_reply("%R1P,0,1:1284,0.5,1.5");
  ASSERT_TRUE(r.reply);
  EXPECT_EQ(r.reply->rc, 1284u);
  // A string holding a comma (CSV_GetInstrumentName), an integer, bytes.
  r = parse_reply("%R1P,0,2:0,\"TS30 0,5\",364100,'1A'");
  ASSERT_TRUE(r.reply) << r.problem;
  ASSERT_EQ(r.reply->values.size(), 3u);
  EXPECT_EQ(*parse_string(r.reply->values[0]), "TS30 0,5");
  EXPECT_EQ(*parse_integer(r.reply->values[1]), 364100);
  EXPECT_EQ(r.reply->values[2], "'1A'");
  // Without a transaction id; with a communication error and no procedure result.
  r = parse_reply("%R1P,0:0");
  ASSERT_TRUE(r.reply);
  EXPECT_EQ(r.reply->transaction, 0u);
  r = parse_reply("%R1P,3081,4:0");
  ASSERT_TRUE(r.reply);
  EXPECT_EQ(r.reply->com_rc, 3081u);
  // An empty value list after the comma is one empty value.
  r = parse_reply("%R1P,0,0:0,");
  ASSERT_TRUE(r.reply);
  EXPECT_EQ(r.reply->values, std::vector<std::string>{""});
}

TEST(GeocomCodec, RefusesBadRepliesWithTheReason) {
  const char* bad[] = {
      "",                           // empty
      "%R1Q,0,0:0",                 // a request echoed
      "%R1p,0,0:0",                 // wrong case
      "R1P,0,0:0",                  // no %
      "%R1P,0,0",                   // no ':'
      "%R1P,x,0:0",                 // non-digit communication code
      "%R1P,0,0x:0",                // bad transaction id
      "%R1P,0,0:",                  // no return code
      "%R1P,0,0:abc",               // non-digit return code
      "%R1P,0,0:99999999",          // too long a code
      "%R1P,0,0:70000",             // beyond 16 bits
      "%R1P,0,0,0:0",               // three header fields
      "%R1P,0,0:0,\"unterminated",  // unterminated string
      "%R1P,0,0:0,\x01\x02",        // control bytes
      "%R1P,-1,0:0",                // a sign
  };
  for (const char* line : bad) {
    const ParsedReply r = parse_reply(line);
    EXPECT_FALSE(r.reply) << line;
    EXPECT_FALSE(r.problem.empty()) << line;
  }
  std::string noise = "%R1P,0,0:0,";
  noise.append(600, '1');
  EXPECT_FALSE(parse_reply(noise).reply);
  const std::string with_nul("%R1P,0,0:0\0", 11);
  EXPECT_FALSE(parse_reply(with_nul).reply);
}

TEST(GeocomCodec, ValuesParseStrictly) {
  EXPECT_DOUBLE_EQ(*parse_double("-1.5e-05"), -1.5e-05);
  EXPECT_DOUBLE_EQ(*parse_double("+2.0"), 2.0);
  EXPECT_FALSE(parse_double(""));
  EXPECT_FALSE(parse_double("1.0x"));
  EXPECT_FALSE(parse_double("nan"));
  EXPECT_FALSE(parse_double("inf"));
  EXPECT_FALSE(parse_double("1e999"));
  EXPECT_EQ(*parse_integer("-42"), -42);
  EXPECT_FALSE(parse_integer("4.2"));
  EXPECT_FALSE(parse_string("\"no end"));
  EXPECT_FALSE(parse_string("bare"));
  EXPECT_FALSE(parse_string("\"a\"b\""));
  EXPECT_EQ(*parse_string("\"\""), "");
}

TEST(GeocomCodec, EncodesValuesInstrumentsRead) {
  EXPECT_EQ(encode_double(0.0), "0.0");
  EXPECT_EQ(encode_double(-0.0), "0.0");
  EXPECT_EQ(encode_double(1.5), "1.5");
  EXPECT_EQ(encode_double(-0.000123), "-0.000123");
  EXPECT_EQ(encode_double(4.817889999999123), "4.817889999999");  // 12 decimals, no exponent
  EXPECT_EQ(encode_string("a\"b\n"), "\"a?b?\"");
  EXPECT_DOUBLE_EQ(*parse_double(encode_double(3.141592653589)), 3.141592653589);
}

TEST(GeocomCodec, EncodedRepliesParseBack) {
  Reply reply{0, 5, 1283, {"4.8", "1.57"}};
  const std::string bytes = encode_reply(reply);
  ASSERT_GE(bytes.size(), 2u);
  EXPECT_EQ(bytes.substr(bytes.size() - 2), "\r\n");
  const ParsedReply back = parse_reply(bytes.substr(0, bytes.size() - 2));
  ASSERT_TRUE(back.reply);
  EXPECT_EQ(*back.reply, reply);
}

TEST(LineAssembler, JoinsBytesIntoLinesAcrossReads) {
  LineAssembler lines;
  lines.feed("%R1P,0,");
  EXPECT_FALSE(lines.next_line());
  EXPECT_TRUE(lines.has_partial());
  lines.feed("0:0\r");
  EXPECT_FALSE(lines.next_line());
  lines.feed("\n\n%R1P,0,1:0\n%R1");
  EXPECT_EQ(lines.next_line(), "%R1P,0,0:0");
  EXPECT_EQ(lines.next_line(), "%R1P,0,1:0");  // bare LF ends a line, the empty one is skipped
  EXPECT_FALSE(lines.next_line());
  EXPECT_TRUE(lines.has_partial());
  lines.clear();
  EXPECT_FALSE(lines.has_partial());
}

TEST(LineAssembler, DropsOverlongLinesWithoutGrowing) {
  LineAssembler lines;
  lines.feed(std::string(5000, 'x'));
  EXPECT_EQ(lines.overflows(), 1u);
  EXPECT_TRUE(lines.has_partial());
  lines.feed("tail\r\n%R1P,0,0:0\r\n");
  EXPECT_EQ(lines.next_line(), "%R1P,0,0:0");  // the rest of the long line went with it
  EXPECT_FALSE(lines.next_line());
}

TEST(GeocomReturnCodes, AreNamedAndClassified) {
  EXPECT_EQ(describe_return_code(1293), "GRC_TMC_BUSY (1293): TMC is busy, no measurement done");
  EXPECT_EQ(classify_return_code(0), CodeClass::ok);
  EXPECT_EQ(classify_return_code(kGrcTmcBusy), CodeClass::transient);
  EXPECT_EQ(classify_return_code(kGrcSysBusy), CodeClass::transient);
  EXPECT_EQ(classify_return_code(kGrcComServerSleeping), CodeClass::transient);
  EXPECT_EQ(classify_return_code(kGrcTmcAccuracyGuarantee), CodeClass::warning);
  EXPECT_EQ(classify_return_code(kGrcTmcNoFullCorrection), CodeClass::warning);
  EXPECT_EQ(classify_return_code(kGrcTmcAngleError), CodeClass::error);
  EXPECT_EQ(classify_return_code(22), CodeClass::error);  // instrument tilted
  EXPECT_EQ(classify_return_code(4711), CodeClass::error);
  EXPECT_NE(describe_return_code(4711).find("4711"), std::string::npos);
  EXPECT_NE(describe_return_code(1802).find("GRC_MOT_HZ_ENCODER"), std::string::npos);
  ASSERT_NE(find_return_code(3081), nullptr);
  EXPECT_EQ(find_return_code(11), nullptr);
}

TEST(GeocomRpc, NamesTheProceduresGyrodCalls) {
  EXPECT_EQ(rpc::name(2107), "TMC_GetAngle5");
  EXPECT_EQ(rpc::name(6004), "MOT_SetVelocity");
  EXPECT_EQ(rpc::name(12345), "RPC");
}

TEST(PrecisionClass, GivesTheSpecsAccuracy) {
  EXPECT_EQ(class_accuracy_arcsec(203), 1.0);  // TPS1200, 1"
  EXPECT_EQ(class_accuracy_arcsec(300), 0.5);  // TS30/TM30
  EXPECT_EQ(class_accuracy_arcsec(0), 3.0);    // TPS1000, 1 mgon
  EXPECT_EQ(class_accuracy_arcsec(202), 5.0);
  EXPECT_FALSE(class_accuracy_arcsec(4));  // a TPS2000 class without an angle spec in the table
  EXPECT_NEAR(kGonPerArcsec, 0.00030864, 1e-8);
}

TEST(StationFaults, ParseAndPrint) {
  const StationFaults f = parse_station_faults("timeout=0.02,garbage=0.01,unplug@500:1.5,busy=0.03");
  EXPECT_DOUBLE_EQ(f.timeout, 0.02);
  EXPECT_DOUBLE_EQ(f.garbage, 0.01);
  EXPECT_DOUBLE_EQ(f.busy, 0.03);
  ASSERT_EQ(f.unplugs.size(), 1u);
  EXPECT_EQ(f.unplugs[0].after_requests, 500u);
  EXPECT_DOUBLE_EQ(f.unplugs[0].seconds, 1.5);
  EXPECT_EQ(parse_station_faults(to_string(f)), f);
  EXPECT_THROW((void)parse_station_faults("timeout=2"), InputError);
  EXPECT_THROW((void)parse_station_faults("bogus=0.1"), InputError);
  EXPECT_THROW((void)parse_station_faults("unplug@5"), InputError);
  EXPECT_THROW((void)parse_station_faults("timeout=0.6,late=0.6"), InputError);
}

}  // namespace
}  // namespace gyrod::link::geocom
