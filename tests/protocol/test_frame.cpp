// Framing: header round trip and every malformed-header case, checked before any allocation.

#include <gtest/gtest.h>

#include "protocol/codec.hpp"
#include "protocol/crc32.hpp"
#include "protocol/frame.hpp"

namespace wavebroker::protocol {
namespace {

Bytes sample_frame() { return frame(Bye{"done"}); }

ErrorCode code_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ProtocolError& e) {
    return e.code();
  }
  ADD_FAILURE() << "no ProtocolError thrown";
  return ErrorCode::internal;
}

TEST(Crc32, MatchesTheStandardCheckValue) {
  // The CRC-32/ISO-HDLC check value of "123456789" is 0xCBF43926 (zlib.crc32 gives the same).
  const std::string s = "123456789";
  EXPECT_EQ(crc32({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()}), 0xCBF43926u);
  EXPECT_EQ(crc32({}), 0u);
}

TEST(Frame, HeaderIsLittleEndianAndRoundTrips) {
  const Bytes payload = {1, 2, 3, 4, 5};
  const auto h = encode_header(MessageType::step_reply, payload);
  EXPECT_EQ(h[0], 'W');
  EXPECT_EQ(h[3], 'K');
  EXPECT_EQ(h[4], 2);  // version 2, low byte first
  EXPECT_EQ(h[5], 0);
  EXPECT_EQ(h[6], 4);  // step_reply
  EXPECT_EQ(h[8], 5);  // length 5
  EXPECT_EQ(h[9], 0);
  const FrameHeader d = decode_header(h);
  EXPECT_EQ(d.version, kProtocolVersion);
  EXPECT_EQ(d.type, MessageType::step_reply);
  EXPECT_EQ(d.length, 5u);
  EXPECT_EQ(d.crc, crc32(payload));
}

TEST(Frame, NextFrameSplitsAStreamAndWaitsForMissingBytes) {
  Bytes stream = sample_frame();
  const Bytes second = frame(Bye{"again"});
  stream.insert(stream.end(), second.begin(), second.end());
  auto first = next_frame(stream);
  ASSERT_TRUE(first);
  EXPECT_EQ(decode_bye(first->payload).reason, "done");
  auto rest = std::span<const std::uint8_t>(stream).subspan(first->consumed);
  auto next = next_frame(rest);
  ASSERT_TRUE(next);
  EXPECT_EQ(decode_bye(next->payload).reason, "again");
  // Every strict prefix of a frame is "need more bytes", never an error.
  for (std::size_t n = 0; n < second.size(); ++n) {
    EXPECT_FALSE(next_frame(std::span<const std::uint8_t>(second).first(n))) << n;
  }
}

TEST(Frame, WrongMagicIsRejected) {
  Bytes f = sample_frame();
  f[0] = 'X';
  EXPECT_EQ(code_of([&] { decode_header(f); }), ErrorCode::bad_magic);
}

TEST(Frame, UnsupportedVersionIsRejected) {
  Bytes f = sample_frame();
  for (std::uint8_t v : {1, 3}) {  // version 1 frames are refused by their header alone
    f[4] = v;
    EXPECT_EQ(code_of([&] { decode_header(f); }), ErrorCode::unsupported_version) << int(v);
  }
}

TEST(Frame, UnknownTypeIsRejected) {
  Bytes f = sample_frame();
  for (std::uint8_t t : {0, 9, 200}) {
    f[6] = t;
    EXPECT_EQ(code_of([&] { decode_header(f); }), ErrorCode::unknown_type) << int(t);
  }
}

TEST(Frame, OversizeLengthIsRejectedFromTheHeaderAlone) {
  Bytes f = sample_frame();
  f.resize(kHeaderSize);  // no payload at all: the check must not need it
  f[8] = 0xFF; f[9] = 0xFF; f[10] = 0xFF; f[11] = 0xFF;  // 4 GiB - 1
  EXPECT_EQ(code_of([&] { decode_header(f); }), ErrorCode::oversize);
  EXPECT_EQ(code_of([&] { next_frame(f); }), ErrorCode::oversize);
  // Exactly at the limit is fine.
  f[8] = 0x00; f[9] = 0x00; f[10] = 0x10; f[11] = 0x00;  // 1 MiB
  EXPECT_EQ(decode_header(f).length, kDefaultMaxPayload);
}

TEST(Frame, TruncatedHeaderIsRejected) {
  const Bytes f = sample_frame();
  EXPECT_EQ(code_of([&] { decode_header(std::span<const std::uint8_t>(f).first(15)); }),
            ErrorCode::truncated);
}

TEST(Frame, CorruptPayloadFailsTheChecksum) {
  Bytes f = sample_frame();
  f.back() ^= 0x01;
  EXPECT_EQ(code_of([&] { next_frame(f); }), ErrorCode::bad_checksum);
}

// PROTOCOL.md §9: the worked examples are the bytes the codec writes, and it reads them back.
TEST(Frame, WorkedExamplesAreTheCodecsBytes) {
  const Bytes bye = {0x57, 0x56, 0x42, 0x4b, 0x02, 0x00, 0x08, 0x00, 0x11, 0x00, 0x00, 0x00,
                     0xfe, 0x5b, 0x95, 0xd6, '{', '"', 'r', 'e', 'a', 's', 'o', 'n', '"', ':',
                     '"', 'd', 'o', 'n', 'e', '"', '}'};
  EXPECT_EQ(frame(Bye{"done"}), bye);
  EXPECT_EQ(decode_bye(next_frame(bye)->payload).reason, "done");
  Bytes step = {0x57, 0x56, 0x42, 0x4b, 0x02, 0x00, 0x03, 0x00, 0x30, 0x00, 0x00, 0x00,
                0xe4, 0xb0, 0x21, 0x64};
  step.resize(16 + 16, 0);  // step = 0, t = 0.0
  for (std::uint8_t b : {0x7b, 0x14, 0xae, 0x47, 0xe1, 0x7a, 0x94, 0x3f, 0x02, 0, 0, 0, 0, 0, 0, 0}) {
    step.push_back(b);  // dt = 0.02, n_gauge = 2, n_two_way = 0
  }
  step.resize(64, 0);  // eta_gauge = {0.0, 0.0}
  EXPECT_EQ(frame(StepRequest{0, 0.0, 0.02, {0.0, 0.0}, {}}), step);
  EXPECT_EQ(decode_step_request(next_frame(step)->payload).dt, 0.02);
}

TEST(Frame, PayloadShorterThanDeclaredIsWrongLength) {
  const Bytes f = sample_frame();
  const FrameHeader h = decode_header(f);
  const auto short_payload = std::span<const std::uint8_t>(f).subspan(kHeaderSize, h.length - 1);
  EXPECT_EQ(code_of([&] { verify_payload(h, short_payload); }), ErrorCode::wrong_length);
}

}  // namespace
}  // namespace wavebroker::protocol

namespace wavebroker::protocol {
namespace {

// Byte-wise reference of the same CRC, to check the slicing-by-8 version on every length/offset.
std::uint32_t crc32_bytewise(std::span<const std::uint8_t> bytes) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::uint8_t b : bytes) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xFFFFFFFFu;
}

TEST(Crc32, SlicedVersionEqualsTheBitwiseDefinition) {
  std::vector<std::uint8_t> data(1037);
  std::uint32_t x = 12345;
  for (auto& b : data) b = static_cast<std::uint8_t>((x = x * 1103515245u + 12345u) >> 16);
  for (std::size_t len : {0, 1, 7, 8, 9, 15, 16, 17, 100, 1037}) {
    for (std::size_t off : {0, 1, 3}) {
      if (off + len > data.size()) continue;
      const std::span<const std::uint8_t> s(data.data() + off, len);
      EXPECT_EQ(crc32(s), crc32_bytewise(s)) << len << "@" << off;
    }
  }
}

}  // namespace
}  // namespace wavebroker::protocol
