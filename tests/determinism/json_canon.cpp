// json_canon: prints a JSON document (or JSON Lines) in a canonical form for comparing the
// outputs of two builds byte for byte (scripts/determinism.sh): members sorted by key, numbers in
// nlohmann_json's shortest round-trip form (so equal text means bit-identical doubles), the
// members named by --drop removed at every depth (the timing keys), and with --jsonl the lines
// sorted (results.jsonl is written in completion order, which depends on the thread count).
// Usage: acsroute_json_canon [--jsonl] [--drop KEY]... FILE       Exit: 0, or 2 on bad input.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

using nlohmann::json;

void Drop(json& j, const std::set<std::string>& keys) {
  if (j.is_object()) {
    for (const std::string& k : keys) j.erase(k);
    for (auto& [k, v] : j.items()) Drop(v, keys);
  } else if (j.is_array()) {
    for (json& v : j) Drop(v, keys);
  }
}

std::string Canon(const std::string& text, const std::set<std::string>& keys) {
  json j = json::parse(text);
  Drop(j, keys);
  return j.dump();
}

}  // namespace

int main(int argc, char** argv) {
  bool jsonl = false;
  std::set<std::string> keys;
  std::string file;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--jsonl") {
      jsonl = true;
    } else if (a == "--drop" && i + 1 < argc) {
      keys.insert(argv[++i]);
    } else if (file.empty() && !a.starts_with("--")) {
      file = a;
    } else {
      std::cerr << "usage: acsroute_json_canon [--jsonl] [--drop KEY]... FILE\n";
      return 2;
    }
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    std::cerr << "acsroute_json_canon: cannot open " << file << "\n";
    return 2;
  }
  try {
    if (!jsonl) {
      std::ostringstream text;
      text << in.rdbuf();
      std::cout << Canon(text.str(), keys) << "\n";
      return 0;
    }
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);)
      if (line.find_first_not_of(" \t\r") != std::string::npos) lines.push_back(Canon(line, keys));
    std::sort(lines.begin(), lines.end());
    for (const std::string& l : lines) std::cout << l << "\n";
  } catch (const json::exception& e) {
    std::cerr << "acsroute_json_canon: " << file << ": " << e.what() << "\n";
    return 2;
  }
  return 0;
}
