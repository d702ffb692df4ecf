// The capture readers below the CLI: the ZIP container, the sigrok session layout, VCD parsing
// and the edge counter's boundaries (tests/capture runs the same through `rwtacho analyze` on
// files from an independent script and from sigrok-cli).
#include <cstdint>
#include <gtest/gtest.h>
#include <string>
#include <sys/resource.h>
#include <vector>
#include <zlib.h>

#include "rwtacho/io/edge_counter.hpp"
#include "rwtacho/io/sigrok_session.hpp"
#include "rwtacho/io/vcd.hpp"
#include "rwtacho/io/zip_archive.hpp"

using namespace rwtacho::io;

namespace {

void put16(std::string& s, std::uint32_t v) {
  s.push_back(static_cast<char>(v & 0xFFU));
  s.push_back(static_cast<char>((v >> 8U) & 0xFFU));
}
void put32(std::string& s, std::uint32_t v) {
  put16(s, v & 0xFFFFU);
  put16(s, v >> 16U);
}

// A ZIP archive of stored (uncompressed) members, written field by field from the ZIP spec.
std::string storedZip(const std::vector<std::pair<std::string, std::string>>& members) {
  std::string out;
  std::string dir;
  for (const auto& [name, data] : members) {
    const auto crc = static_cast<std::uint32_t>(
        crc32(0L, reinterpret_cast<const Bytef*>(data.data()), static_cast<uInt>(data.size())));
    const auto offset = static_cast<std::uint32_t>(out.size());
    put32(out, 0x04034b50U);
    put16(out, 10);
    put16(out, 0);
    put16(out, 0);  // stored
    put32(out, 0);  // time, date
    put32(out, crc);
    put32(out, static_cast<std::uint32_t>(data.size()));
    put32(out, static_cast<std::uint32_t>(data.size()));
    put16(out, static_cast<std::uint32_t>(name.size()));
    put16(out, 0);
    out += name + data;
    put32(dir, 0x02014b50U);
    put16(dir, 20);
    put16(dir, 10);
    put16(dir, 0);
    put16(dir, 0);
    put32(dir, 0);
    put32(dir, crc);
    put32(dir, static_cast<std::uint32_t>(data.size()));
    put32(dir, static_cast<std::uint32_t>(data.size()));
    put16(dir, static_cast<std::uint32_t>(name.size()));
    put32(dir, 0);  // extra, comment lengths
    put32(dir, 0);  // disk, internal attributes
    put32(dir, 0);  // external attributes
    put32(dir, offset);
    dir += name;
  }
  const auto dirOffset = static_cast<std::uint32_t>(out.size());
  out += dir;
  put32(out, 0x06054b50U);
  put32(out, 0);
  put16(out, static_cast<std::uint32_t>(members.size()));
  put16(out, static_cast<std::uint32_t>(members.size()));
  put32(out, static_cast<std::uint32_t>(dir.size()));
  put32(out, dirOffset);
  put16(out, 0);
  return out;
}

std::string session(const std::string& version, const std::string& metadata, const std::string& samples) {
  return storedZip({{"version", version}, {"metadata", metadata}, {"logic-1-1", samples}});
}

const char* kMeta2ch =
    "[global]\nsigrok version=test\n\n[device 1]\ncapturefile=logic-1\ntotal probes=8\n"
    "samplerate=1 kHz\nprobe2=clk\nprobe5=tacho\nunitsize=1\n";

}  // namespace

TEST(ZipArchive, ReadsStoredMembersAndNamesAMissingOne) {
  ZipArchive z;
  ASSERT_EQ(z.open(storedZip({{"a", "hello"}, {"b", ""}}), "t.zip"), "");
  std::string out;
  EXPECT_EQ(z.extract("a", out), "");
  EXPECT_EQ(out, "hello");
  EXPECT_NE(z.extract("c", out).find("member c: not in the archive"), std::string::npos);
}

TEST(ZipArchive, CrcMismatchIsCorrupt) {
  std::string zip = storedZip({{"a", "hello"}});
  zip[30 + 1 + 1] ^= 0x20;  // a byte of the member's data
  ZipArchive z;
  ASSERT_EQ(z.open(zip, "t.zip"), "");
  std::string out;
  EXPECT_NE(z.extract("a", out).find("CRC-32 mismatch"), std::string::npos);
}

TEST(ZipArchive, CutFileIsTruncatedAndTextIsNotAZip) {
  const std::string zip = storedZip({{"a", "hello"}});
  ZipArchive z;
  EXPECT_NE(z.open(zip.substr(0, zip.size() - 5), "t.zip").find("truncated"), std::string::npos);
  EXPECT_NE(z.open("t,count\n", "t.zip").find("not a ZIP archive"), std::string::npos);
}

// A corrupt (or hostile) 100-byte archive whose directory claims a deflated member of 512 MiB:
// the reader allocated the claimed size before inflating a byte (found in review while writing
// fuzz_sigrok; corpus/fuzz_sigrok/regress_claims_4gib makes a 4 GiB claim past libFuzzer's malloc
// limit). Memory now follows the data inflated.
TEST(ZipArchive, AMemberClaimingMoreThanItsDataNeverAllocatesTheClaim) {
  std::string zip = storedZip({{"a", "not a deflate stream"}});
  const std::size_t central = zip.size() - 22 - (46 + 1);
  zip[8] = 8;             // local header: method deflate
  zip[central + 10] = 8;  // directory entry: method deflate
  zip[central + 24] = 0;  // uncompressed size 0x20000000 (512 MiB)
  zip[central + 25] = 0;
  zip[central + 26] = 0;
  zip[central + 27] = 0x20;
  ZipArchive z;
  ASSERT_EQ(z.open(zip, "t.zip"), "");
  rusage before{};
  ::getrusage(RUSAGE_SELF, &before);
  std::string out;
  EXPECT_NE(z.extract("a", out).find("corrupt compressed data"), std::string::npos);
  rusage after{};
  ::getrusage(RUSAGE_SELF, &after);
  EXPECT_LT(after.ru_maxrss - before.ru_maxrss, 64 * 1024)
      << "peak RSS grew by " << (after.ru_maxrss - before.ru_maxrss) << " KiB";
}

TEST(SigrokSession, EnabledChannelsArePackedInProbeOrder) {
  // probe2 (clk) is bit 0, probe5 (tacho) bit 1: tacho rises at samples 2 and 6
  const std::string samples = {0, 1, 2, 3, 0, 1, 2, 2};
  LogicTrace tr;
  ASSERT_EQ(parseSigrokSession(session("2", kMeta2ch, samples), "s.sr", "tacho", tr), "");
  EXPECT_EQ(tr.channels, (std::vector<std::string>{"clk", "tacho"}));
  EXPECT_EQ(tr.rising, (std::vector<std::int64_t>{2, 6}));
  EXPECT_EQ(tr.falling, (std::vector<std::int64_t>{4}));
  EXPECT_EQ(tr.initialLevel, 0);
  EXPECT_DOUBLE_EQ(tr.tickSec, 1e-3);
  EXPECT_EQ(tr.endTick, 7);
}

TEST(SigrokSession, BadSessionsAreNamed) {
  LogicTrace tr;
  EXPECT_NE(parseSigrokSession(session("3", kMeta2ch, "\0"), "s.sr", "tacho", tr).find("version '3'"),
            std::string::npos);
  EXPECT_NE(parseSigrokSession(session("2", kMeta2ch, "\0"), "s.sr", "D0", tr).find("0:clk, 1:tacho"),
            std::string::npos);
  std::string meta = kMeta2ch;
  meta.replace(meta.find("1 kHz"), 5, "fast");
  EXPECT_NE(parseSigrokSession(session("2", meta, "\0"), "s.sr", "tacho", tr).find("samplerate 'fast'"),
            std::string::npos);
  EXPECT_NE(parseSigrokSession(storedZip({{"x", "y"}}), "s.sr", "tacho", tr).find("not a sigrok session"),
            std::string::npos);
}

TEST(SigrokSession, SampleRates) {
  double hz = 0.0;
  EXPECT_TRUE(parseSampleRate("1 MHz", hz));
  EXPECT_DOUBLE_EQ(hz, 1e6);
  EXPECT_TRUE(parseSampleRate("250 kHz", hz));
  EXPECT_DOUBLE_EQ(hz, 250e3);
  EXPECT_TRUE(parseSampleRate("2500000", hz));
  EXPECT_DOUBLE_EQ(hz, 2.5e6);
  EXPECT_FALSE(parseSampleRate("", hz));
  EXPECT_FALSE(parseSampleRate("-1 Hz", hz));
}

// Errors quoted the file's bytes raw: a NUL cut the message, escape codes reached the terminal
// (found by fuzz_vcd and fuzz_sigrok; corpus regress_unprintable_*). Now one printable line.
static bool printableLine(const std::string& s) {
  for (const char c : s) {
    if (c < 0x20 || c > 0x7E) {
      return false;
    }
  }
  return !s.empty();
}

TEST(CaptureReaders, ErrorsQuoteTheFileAsOnePrintableLine) {
  const std::string esc = std::string("\x1b[2J\0\xff", 5);
  LogicTrace tr;
  const std::string header = "$timescale 1 ns $end\n$var wire 1 ! t $end\n$enddefinitions $end\n";
  for (const std::string& text :
       {"$timescale 1 ns $end\n" + esc + "\n", "$timescale 1 ns $end\n$var" + esc + "\n", header + "#1" + esc + "\n",
        header + "#1\n1" + esc + "\n", "$timescale 1 " + esc + " $end\n"}) {
    const std::string err = parseVcd(text, "a.vcd", "t", tr);
    EXPECT_TRUE(printableLine(err)) << err;
    EXPECT_EQ(err.rfind("a.vcd:", 0), 0U) << err;
  }
  for (const std::string& s :
       {session("2" + esc, kMeta2ch, "\x01"),
        session("2", "[device 1]\ncapturefile=logic-1\nsamplerate=1 k" + esc + "\n", "\x01"),
        session("2", "[device 1]\ncapturefile=" + esc + "\nsamplerate=1 kHz\nunitsize=1\nprobe1=D0\n", "\x01"),
        session("2", std::string(kMeta2ch) + "probe7=" + esc + "\n", "\x01")}) {
    const std::string err = parseSigrokSession(s, "a.sr", "nosuch", tr);
    EXPECT_TRUE(printableLine(err)) << err;
    EXPECT_EQ(err.rfind("a.sr: ", 0), 0U) << err;
  }
}

// fuzz_vcd (CI, 2026-12-15; corpus regress_channel_list_*): a capture of many channels with long,
// unprintable names got an error of 807 bytes, the whole channel list with every name quoted.
// The message stays one short line: the names are cut, the list stops with the count in all.
TEST(CaptureReaders, AChannelListInAnErrorIsOneShortLine) {
  const std::string ugly = std::string(40, '\xb3') + std::string(20, '\x10');
  std::string text = "$timescale 1 us $end\n";
  for (int i = 0; i < 30; ++i) {
    text += "$var wire 1 " + std::string(1, static_cast<char>('!' + i)) + " " + ugly + std::to_string(i) + " $end\n";
  }
  text += "$enddefinitions $end\n#0\n#10\n";
  LogicTrace tr;
  for (const std::string& wanted : {std::string("nosuch"), std::string("99"), std::string()}) {
    const std::string err = parseVcd(text, "a.vcd", wanted, tr);
    EXPECT_TRUE(printableLine(err)) << err;
    EXPECT_EQ(err.rfind("a.vcd: ", 0), 0U) << err;
    EXPECT_LE(err.size(), 480U) << err;
    EXPECT_NE(err.find("30 channels"), std::string::npos) << err;
    EXPECT_NE(err.find("0:\\xB3\\xB3"), std::string::npos) << err;  // the first names are still listed
  }
  std::string meta = "[device 1]\ncapturefile=logic-1\nsamplerate=1 kHz\nunitsize=4\n";
  for (int i = 1; i <= 32; ++i) {
    meta += "probe" + std::to_string(i) + "=" + ugly + "\n";
  }
  const std::string err = parseSigrokSession(session("2", meta, std::string(4, '\0')), "a.sr", "nosuch", tr);
  EXPECT_TRUE(printableLine(err)) << err;
  EXPECT_LE(err.size(), 480U) << err;
  EXPECT_NE(err.find("32 channels"), std::string::npos) << err;
}

// A $var whose name is only a bit range ("[7:0]") became a channel without a name (found by
// fuzz_vcd, corpus regress_var_named_only_by_its_range): now refused with its line.
TEST(Vcd, AVariableWithoutANameIsRefused) {
  LogicTrace tr;
  const std::string err =
      parseVcd("$timescale 1 us $end\n$var wire 1 ! [7:0] $end\n$enddefinitions $end\n#0\n0!\n", "a.vcd", "", tr);
  EXPECT_NE(err.find("a.vcd:2: $var ! has no name"), std::string::npos) << err;
}

TEST(Vcd, ABitRangeThatDoesNotSpanTheWidthIsRefused) {
  // fuzz_vcd: an 8-bit $var declared [5555555555555557:0] made a bit of it index its value far out
  // of range (a crash); a range must span exactly the declared width
  const std::string head = "$timescale 1 us $end\n$var wire 1 ! t $end\n";
  const std::string tail = " $end\n$enddefinitions $end\n#0\n0! b0 &\n#5\nb10000001 &\n#9\n";
  for (const char* range : {"[5555555555555557:0]", "[7:1]", "[0:8]", "[-9223372036854775807:0]"}) {
    LogicTrace tr;
    const std::string err = parseVcd(head + "$var wire 8 & bus " + std::string(range) + tail, "a.vcd", "bus[0]", tr);
    EXPECT_NE(err.find("a.vcd:3: bit range '" + std::string(range) + "' of $var bus spans"), std::string::npos)
        << range << ": " << err;
    EXPECT_NE(err.find("its width is 8"), std::string::npos) << err;
  }
  LogicTrace tr;
  ASSERT_EQ(parseVcd(head + "$var wire 8 & bus [0:7]" + tail, "a.vcd", "bus[0]", tr), "");
  EXPECT_EQ(tr.rising, (std::vector<std::int64_t>{5}));
}

TEST(Vcd, ScalarChangesXAndRepeatedValues) {
  // 0 -> x -> 1 is one rising edge, at the 1; a repeated 1 is no edge
  const std::string text =
      "$timescale 10 us $end $scope module top $end $var wire 1 ! t $end $var reg 1 \" o $end\n"
      "$upscope $end $enddefinitions $end\n#0 $dumpvars 0! 1\" $end\n#5 x!\n#7 1!\n#9 1!\n#12 0! 0\"\n#20\n";
  LogicTrace tr;
  ASSERT_EQ(parseVcd(text, "a.vcd", "top.t", tr), "");
  EXPECT_EQ(tr.rising, (std::vector<std::int64_t>{7}));
  EXPECT_EQ(tr.falling, (std::vector<std::int64_t>{12}));
  EXPECT_EQ(tr.endTick, 20);
  EXPECT_DOUBLE_EQ(tr.tickSec, 1e-5);
  EXPECT_EQ(tr.initialLevel, 0);
}

TEST(Vcd, ChangesBeforeTheFirstTimestampAreTheStartLevelNotEdges) {
  // values given before any #T (a $dumpvars without a time, or changes after it) hold at the
  // first timestamp: the last of them is the start level, and none is an edge before the capture
  const std::string text =
      "$timescale 1 us $end $var wire 1 ! t $end $enddefinitions $end\n"
      "$dumpvars 0! $end\n1!\n0!\n1!\n#100\n0!\n#200\n";
  LogicTrace tr;
  ASSERT_EQ(parseVcd(text, "a.vcd", "t", tr), "");
  EXPECT_EQ(tr.startTick, 100);
  EXPECT_EQ(tr.initialLevel, 1);
  EXPECT_TRUE(tr.rising.empty());
  EXPECT_EQ(tr.falling, (std::vector<std::int64_t>{100}));
  EXPECT_EQ(tr.endTick, 200);
}

TEST(Vcd, ErrorsNameTheLine) {
  LogicTrace tr;
  const std::string head = "$timescale 1 ns $end $var wire 1 ! t $end $enddefinitions $end\n";
  EXPECT_NE(parseVcd(head + "#5 1!\n#3 0!\n", "a.vcd", "t", tr).find("a.vcd:3: time goes back"), std::string::npos);
  EXPECT_NE(parseVcd(head + "#5 1?\n", "a.vcd", "t", tr).find("a.vcd:2: value change for undeclared identifier '?'"),
            std::string::npos);
  EXPECT_NE(parseVcd("$timescale 3 ns $end", "a.vcd", "t", tr).find("$timescale '3ns'"), std::string::npos);
}

TEST(EdgeCounter, EdgeOnABoundaryBelongsToTheSampleEndingThere) {
  LogicTrace tr;
  tr.channel = "t";
  tr.tickSec = 1e-3;
  tr.endTick = 350;
  tr.rising = {0, 100, 101, 199, 200, 250, 301};
  EdgeCountOptions o;
  o.tsSec = 0.1;
  CountLog log;
  ASSERT_EQ(countEdges(tr, o, log), "");
  // boundaries 0, 100, 200, 300: (0,100] (100,200] (200,300]; the edge at 0 is before the first
  EXPECT_EQ(log.count, (std::vector<std::int64_t>{1, 3, 1}));
  ASSERT_EQ(log.t.size(), 3U);
  EXPECT_NEAR(log.t[2], 0.3, 1e-12);
  o.boundaryPhaseSec = 0.05;  // boundaries 50, 150, 250, 350
  ASSERT_EQ(countEdges(tr, o, log), "");
  EXPECT_EQ(log.count, (std::vector<std::int64_t>{2, 3, 1}));
}

TEST(EdgeCounter, NoEdgesAndTooShortCapturesAreNamed) {
  LogicTrace tr;
  tr.channel = "D3";
  tr.tickSec = 1e-6;
  tr.endTick = 1000;
  tr.initialLevel = 1;
  EdgeCountOptions o;
  o.tsSec = 1e-4;
  CountLog log;
  EXPECT_NE(countEdges(tr, o, log).find("channel D3 has no rising edges"), std::string::npos);
  tr.rising = {10};
  o.tsSec = 0.01;
  EXPECT_NE(countEdges(tr, o, log).find("shorter than one sample"), std::string::npos);
}

// Found by fuzz_vcd in CI (tests/fuzz/corpus/fuzz_vcd/regress_change_undone_in_the_same_instant):
// a rise and a fall of one signal at one time were both recorded, at the same tick, so the trace
// held a falling edge from level 0. The level at a time is its last value there: no edge.
TEST(CaptureReaders, AChangeUndoneInTheSameInstantIsNoEdge) {
  LogicTrace tr;
  const std::string text =
      "$timescale 1 us $end\n$var wire 1 ! t $end\n$enddefinitions $end\n#0\n0!\n"
      "#10\n1!\n0!\n#20\n1!\n#30\n0!\n1!\n0!\n#40\n";
  ASSERT_EQ(parseVcd(text, "a.vcd", "t", tr), "");
  EXPECT_EQ(tr.rising, (std::vector<std::int64_t>{20}));
  EXPECT_EQ(tr.falling, (std::vector<std::int64_t>{30}));
}
