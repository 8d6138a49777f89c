// The loader under random damage: seeded mutations of config/paper.yaml (deleted spans, inserted YAML
// syntax, duplicated and swapped lines, extreme numbers, truncation, stray bytes).  Every case must
// either load or throw ConfigError with messages; anything else (another exception, a crash, a hang,
// which ctest's timeout catches) is a defect.  The seed is fixed, so a failure names a case that
// reproduces.
#include <cstdint>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scenario/scenario_loader.hpp"

namespace hfc {
namespace {

std::string paper_text() {
  std::ifstream in(std::string(HFC_SOURCE_DIR) + "/config/paper.yaml");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string& t) {
  std::vector<std::string> v;
  std::stringstream ss(t);
  for (std::string l; std::getline(ss, l);) v.push_back(l);
  return v;
}

std::string joined(const std::vector<std::string>& v) {
  std::string t;
  for (const auto& l : v) t += l + "\n";
  return t;
}

std::string mutate(std::string t, std::mt19937_64& rng) {
  static const std::vector<std::string> tokens = {
      "[", "]", "{", "}", ":", ": ", "- ", "? ", "&a ", "*a", "*b", "&a [*a]", "!!binary ", "!!str ", "'", "\"",
      "#", "\t", "\n", "\n  ", "---\n", "...\n", ",", "|", ">", "%YAML 1.2\n", "? [x]\n: 1\n", "name: dup\n",
      "extends: /dev/zero\n", "extends: .\n", "extends: paper.yaml\n", "uavs: []\n", "graph: {}\n", "<<: *a\n",
      "\x01", "\xff", "\xc3", std::string(1, '\0')};
  static const std::vector<std::string> numbers = {"1e308",  "-1e308", "1e-320", "-0",   ".nan", ".inf", "-.inf",
                                                   "0",      "-1",     "1e400",  "0x10", "1_000", "99999999999999999999",
                                                   "2147483648", "-2147483649", "1e8", "0.0000001", "3.", "true", "~"};
  auto pick = [&](size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng); };
  switch (pick(8)) {
    case 0: {  // delete a span
      if (t.empty()) break;
      const size_t at = pick(t.size());
      t.erase(at, 1 + pick(20));
      break;
    }
    case 1:  // insert a token
      t.insert(pick(t.size() + 1), tokens[pick(tokens.size())]);
      break;
    case 2: {  // duplicate a line
      auto v = lines_of(t);
      if (v.empty()) break;
      const size_t i = pick(v.size());
      v.insert(v.begin() + static_cast<long>(pick(v.size() + 1)), v[i]);
      t = joined(v);
      break;
    }
    case 3: {  // swap two lines
      auto v = lines_of(t);
      if (v.size() < 2) break;
      std::swap(v[pick(v.size())], v[pick(v.size())]);
      t = joined(v);
      break;
    }
    case 4: {  // an extreme number in place of one
      std::vector<size_t> digits;
      for (size_t i = 0; i < t.size(); ++i)
        if (std::isdigit(static_cast<unsigned char>(t[i])) && (i == 0 || !std::isdigit(static_cast<unsigned char>(t[i - 1]))))
          digits.push_back(i);
      if (digits.empty()) break;
      const size_t at = digits[pick(digits.size())];
      size_t end = at;
      while (end < t.size() && (std::isdigit(static_cast<unsigned char>(t[end])) || t[end] == '.' || t[end] == 'e' || t[end] == '-'))
        ++end;
      t.replace(at, end - at, numbers[pick(numbers.size())]);
      break;
    }
    case 5:  // truncate
      t.resize(pick(t.size() + 1));
      break;
    case 6: {  // a stray byte
      if (t.empty()) break;
      t[pick(t.size())] = static_cast<char>(pick(256));
      break;
    }
    default: {  // re-indent a line
      auto v = lines_of(t);
      if (v.empty()) break;
      auto& l = v[pick(v.size())];
      if (pick(2) && !l.empty() && l[0] == ' ')
        l.erase(0, 1 + pick(std::min<size_t>(l.size(), 4)));
      else
        l.insert(0, std::string(1 + pick(4), ' '));
      t = joined(v);
      break;
    }
  }
  return t;
}

TEST(ScenarioLoaderFuzz, ThousandsOfMutationsLoadOrAreRefusedWithMessages) {
  const std::string paper = paper_text();
  ASSERT_FALSE(paper.empty());
  std::mt19937_64 rng(20261216);
  int loaded = 0, refused = 0;
  constexpr int kCases = 4000;
  for (int c = 0; c < kCases; ++c) {
    std::string t = paper;
    const int n = 1 + static_cast<int>(rng() % 3);
    for (int m = 0; m < n; ++m) t = mutate(t, rng);
    try {
      parse_scenario(t, std::string(HFC_SOURCE_DIR) + "/config/fuzz.yaml");
      ++loaded;
    } catch (const ConfigError& e) {
      ASSERT_FALSE(e.messages().empty()) << "case " << c;
      for (const auto& m : e.messages()) ASSERT_FALSE(m.empty()) << "case " << c;
      ++refused;
    } catch (const std::exception& e) {
      FAIL() << "case " << c << ": " << typeid(e).name() << ": " << e.what() << "\n--- input ---\n" << t;
    }
  }
  // Both outcomes occur: the mutations are neither all harmless nor all fatal.
  EXPECT_GT(loaded, kCases / 20);
  EXPECT_GT(refused, kCases / 4);
  std::printf("%d mutated configurations: %d loaded, %d refused with messages\n", kCases, loaded, refused);
}

}  // namespace
}  // namespace hfc
