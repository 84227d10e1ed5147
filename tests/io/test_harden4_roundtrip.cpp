// Hardening round 4, class 6: text that leaves for another reader comes back the same. A word
// quoted for bash is read back by bash; the page's URL fragment is read back by the page's own
// parser; a run's provenance command keeps every option that shaped the folder and gives the
// same arguments back; CCSDS errors never carry a raw control byte of the file; and the OEM
// oddities (another centre, a garbage degree, positions of 1e300 km) are refused at their line.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/cli_run.hpp"
#include "tests/refusal_util.hpp"
#include "io/ccsds.hpp"
#include "process/files.hpp"
#include "io/run_folder.hpp"

using namespace marsadcs;
using namespace marsadcs::test;
namespace fs = std::filesystem;

namespace harden4_roundtrip {

// What `SHELL script` prints, the script being `printf %s WORD` (WORD as given, unquoted here).
std::string printed_by(const std::string& shell, const std::string& dir, const std::string& word) {
  const std::string script = dir + "/print.sh", out = dir + "/print.out";
  std::ofstream(script, std::ios::binary) << "printf %s " << word << "\n";
  const int rc = std::system((shell + " '" + script + "' > '" + out + "'").c_str());
  REQUIRE(rc == 0);
  return slurp(out);
}

// The arguments bash makes of a command line (the words after its first), NUL-separated.
std::vector<std::string> words_of(const std::string& dir, const std::string& command) {
  const std::string script = dir + "/words.sh", out = dir + "/words.out";
  std::ofstream(script, std::ios::binary) << "set -- " << command << "\nshift\nprintf '%s\\0' \"$@\"\n";
  REQUIRE(std::system(("bash '" + script + "' > '" + out + "'").c_str()) == 0);
  const std::string all = slurp(out);
  std::vector<std::string> words;
  for (std::size_t a = 0, b; (b = all.find('\0', a)) != std::string::npos; a = b + 1) words.push_back(all.substr(a, b - a));
  return words;
}

// Names that break a naive quote: control characters (ESC, newline, tab, DEL, \x01), quotes,
// backslashes, $, globs, spaces, UTF-8, a leading dash, the empty word.
const std::vector<std::string> kAwkwardWords = {
    "plain/path.toml", "with space", "it's", "back\\slash", "$HOME", "*.toml", "a\"b", "\x1b[31mred\x1b[0m",
    "new\nline", "tab\there", "del\x7f", "\x01start", "caf\xc3\xa9", "-dash", "", "'", "$'x'", "!bang", "~tilde",
    "semi;colon", "a\\x41"};

}  // namespace harden4_roundtrip

using namespace harden4_roundtrip;

TEST_CASE("shell_word: bash reads every word back byte for byte, control characters included", "[io]") {
  const std::string dir = scratch_dir("harden4_shell_word");
  for (const std::string& w : kAwkwardWords) {
    INFO(excerpt(w) << " quoted as " << excerpt(shell_word(w)));
    CHECK(printed_by("bash", dir, shell_word(w)) == w);
    // Shown to a person: the quoted word holds no control byte (a newline would split the line).
    const std::string q = shell_word(w);
    CHECK(std::none_of(q.begin(), q.end(), [](char c) { return (unsigned char)c < 0x20 || c == 0x7f; }));
    // sh_quote is for /bin/sh (dash: no $'...'): the bytes reach the program as they are.
    CHECK(printed_by("sh", dir, sh_quote(w)) == w);
  }
  // A plain word stays as it is (the common command line reads as typed).
  CHECK(shell_word("assets/scenarios/paper.toml") == "assets/scenarios/paper.toml");
  CHECK(shell_word("with space") == "'with space'");
  CHECK(shell_word("a\nb") == "$'a\\x0Ab'");
}

TEST_CASE("run's provenance command keeps --no-frames and an awkward scenario name, and bash reads it back", "[cli]") {
  const std::string dir = scratch_dir("harden4_provenance");
  // A file name with an escape sequence, a newline, a quote and a space.
  const std::string name = dir + "/s \x1b[1m'x\n.toml";
  std::ofstream(name) << "[simulation]\nmission_duration = 200.0\nmode_duration = 100.0\n";
  const std::string out = dir + "/out";
  const CliResult r = run_marsadcs({"run", "--scenario", name, "--out", out, "--no-video", "--no-frames", "--size", "160x90"}, dir);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::string command = read_provenance(out + "/provenance.toml").command;
  INFO(excerpt(command));
  CHECK(command.find('\x1b') == std::string::npos);
  CHECK(command.find('\n') == std::string::npos);
  const std::vector<std::string> expected = {"run", "--scenario", name, "--out", out, "--size", "160x90", "--no-frames", "--no-video"};
  CHECK(words_of(dir, command) == expected);
}

TEST_CASE("the page's URL fragment: what it writes it reads back, and a time that is not a number is no time", "[io]") {
  if (std::system("command -v node >/dev/null 2>&1") != 0) FAIL("node not found: install Debian's nodejs (scripts/setup.sh)");
  const std::string dir = scratch_dir("harden4_fragment");
  // report.js in node with the two globals it touches at load (no timeline, no campaign: init
  // does nothing), then its fragment codec: format -> parse gives the same case and time (to the
  // millisecond format keeps), and the garbage that used to reach seek() as NaN is refused.
  const std::string js = dir + "/check.js";
  std::ofstream(js) << "global.window = {}; global.document = { readyState: 'complete' };\n"
                    << "require('" << MARSADCS_SOURCE_DIR << "/assets/report.js');\n"
                    << "const f = window.marsadcsFragment; let bad = [];\n"
                    << "for (const t of [0, 1, 0.001, 123.4567, 6499.9995, 1e-7, 1e21, -5, 2.5e6]) {\n"
                    << "  const p = f.parse(f.format('mission', t));\n"
                    << "  if (!p || p.kase !== 'mission' || p.t !== Number(t.toFixed(3))) bad.push('roundtrip ' + t);\n"
                    << "}\n"
                    << "for (const h of ['#mission&t=', '#mission&t=.', '#mission&t=1.2.3', '#mission&t=e5', '#mission&t=1e999',\n"
                    << "                 '#mission&t=--1', '#mission&t=+', '#mission&t=1e', '#mission&t=NaN', '#mission&t=0x10'])\n"
                    << "  if (f.parse(h) !== null) bad.push('accepted ' + h);\n"
                    << "const ok = f.parse('#gmo&t=12.5'); if (!ok || ok.t !== 12.5) bad.push('#gmo&t=12.5');\n"
                    << "process.stdout.write(bad.length ? bad.join('\\n') : 'ok');\n";
  const std::string out = dir + "/out.txt";
  REQUIRE(std::system(("node '" + js + "' > '" + out + "' 2>&1").c_str()) == 0);
  CHECK(slurp(out) == "ok");
}

namespace harden4_roundtrip {

// A one-segment OEM of two states, with extra metadata lines and the first state (km, km/s).
std::string oem_text(const std::string& meta, const std::string& state = "3796 0 0 0 3.3 0") {
  return "CCSDS_OEM_VERS = 2.0\nCREATION_DATE = 2026-12-15T00:00:00\nORIGINATOR = T\nMETA_START\nOBJECT_NAME = S\n"
         "OBJECT_ID = S\nCENTER_NAME = MARS\nREF_FRAME = MCI\nTIME_SYSTEM = UTC\nSTART_TIME = 2030-01-01T00:00:00\n"
         "STOP_TIME = 2030-01-01T00:05:00\n" +
         meta + "META_STOP\n2030-01-01T00:00:00 " + state + "\n2030-01-01T00:05:00 3796 990 0 0 3.3 0\n";
}

}  // namespace harden4_roundtrip

TEST_CASE("CCSDS errors escape the file's control bytes; OEM oddities refused at their line", "[io]") {
  // The first line's value with an escape sequence: shown as \x1B, never raw.
  const std::string aem = test::refusal_of([] { parse_aem("CCSDS_AEM_VERS = \x1b[2J2.0\n", "e.aem"); });
  CHECK(aem.find("e.aem:1: CCSDS_AEM_VERS = \\x1B[2J2.0: only versions") == 0);
  CHECK(aem.find('\x1b') == std::string::npos);
  const std::string key = test::refusal_of([] { parse_aem("\x1b]0;t\x07 = 2.0\n", "e.aem"); });
  CHECK(key.find('\x1b') == std::string::npos);
  CHECK(key.find("\\x1B]0;t\\x07") != std::string::npos);

  CHECK_NOTHROW(parse_oem(oem_text(""), "o.oem"));
  CHECK_NOTHROW(parse_oem(oem_text("INTERPOLATION = LAGRANGE\nINTERPOLATION_DEGREE = 7\n"), "o.oem"));
  // Another centre: line 7 is CENTER_NAME.
  std::string earth = oem_text("");
  earth.replace(earth.find("CENTER_NAME = MARS"), 18, "CENTER_NAME = EARTH");
  CHECK(test::refusal_of([&] { parse_oem(earth, "o.oem"); }).find("o.oem:7: CENTER_NAME = 'EARTH': marsadcs reads Mars-centred") == 0);
  // Degrees that are not the standard's integer, and a degree linear interpolation has not (line 12).
  for (const char* d : {"5.0", "1e1", "+5", "5x", "0", "33", "999999999999"}) {
    INFO(d);
    const std::string msg = test::refusal_of([&] {
      parse_oem(oem_text("INTERPOLATION = LAGRANGE\nINTERPOLATION_DEGREE = " + std::string(d) + "\n"), "o.oem");
    });
    CHECK(msg.find("o.oem:13: INTERPOLATION_DEGREE = '" + std::string(d) + "': must be a whole number in 1..32") == 0);
  }
  CHECK(test::refusal_of([] { parse_oem(oem_text("INTERPOLATION_DEGREE = 7\n"), "o.oem"); })
            .find("o.oem:12: INTERPOLATION_DEGREE = 7 with LINEAR interpolation (the default)") == 0);
  // Positions of 1e300 km (line 13: the first state), and faster than light.
  CHECK(test::refusal_of([] { parse_oem(oem_text("", "1e300 0 0 0 3.3 0"), "o.oem"); }).find("o.oem:13: position of 1E+300 km from Mars") == 0);
  CHECK(test::refusal_of([] { parse_oem(oem_text("", "3796 0 0 3e5 0 0"), "o.oem"); }).find("velocity") != std::string::npos);
}
