// scene_docs: writes, or checks, the key tables of the markdown docs from the scene schema
// (scene/scene_schema.h), so each key's type, default, range and meaning is written once.
//   scene_docs --write docs/scene-format.md docs/data-sources.md docs/figures.md
//   scene_docs --check docs/scene-format.md docs/data-sources.md docs/figures.md   (the ctest)
// --check exits 1 when a table differs from the schema, a marker names no section, or a section
// appears in none of the files, and prints what to run.
//   scene_docs --write-dict fuzz/scene.dict | --check-dict fuzz/scene.dict
// writes (checks) the libFuzzer dictionary of every key, table header and enum value.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "scene/output_file.h"
#include "scene/scene_schema.h"

namespace {

std::string readAll(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

// libFuzzer's dictionary format: one quoted token per line, with \" and \\ escaped.
std::string dictionary() {
  std::set<std::string> tokens;
  for (const auto& section : gt::scene::schemaDocs()) {
    if (!section.path.empty()) {
      tokens.insert(section.heading.substr(0, section.heading.find(" with ")));
      tokens.insert(section.path);
    }
    for (const auto& key : section.keys) {
      tokens.insert(key.name + " = ");
      for (const std::string& choice : key.choices) tokens.insert("\"" + choice + "\"");
    }
  }
  std::string out =
      "# Every scene key, table and enum value, from the schema (tools/scene_docs.cpp).\n";
  for (const std::string& token : tokens) {
    std::string escaped;
    for (const char c : token) {
      if (c == '"' || c == '\\') escaped += '\\';
      escaped += c;
    }
    out += "\"" + escaped + "\"\n";
  }
  return out;
}

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if ((mode == "--write-dict" || mode == "--check-dict") && argc == 3) {
    try {
      const std::string text = dictionary();
      if (mode == "--write-dict") {
        gt::scene::writeTextFile(argv[2], text);
        return 0;
      }
      if (readAll(argv[2]) == text) return 0;
      std::cerr << argv[2] << " differs from the schema; run: build/bin/scene_docs --write-dict "
                << argv[2] << "\n";
      return 1;
    } catch (const std::exception& e) {
      std::cerr << "scene_docs: " << e.what() << "\n";
      return 2;
    }
  }
  if ((mode != "--write" && mode != "--check") || argc < 3) {
    std::cerr << "usage: scene_docs --write|--check FILE.md...\n"
                 "       scene_docs --write-dict|--check-dict FILE.dict\n";
    return 2;
  }
  try {
    bool stale = false;
    std::set<std::string> shown;
    for (int i = 2; i < argc; ++i) {
      const std::filesystem::path file = argv[i];
      const std::string before = readAll(file);
      std::vector<std::string> unknown;
      const std::string after = gt::scene::regenerateKeyTables(before, unknown);
      for (const std::string& id : unknown) {
        std::cerr << file.string() << ": <!-- keys: " << id << " --> names no schema section\n";
        stale = true;
      }
      for (const auto& section : gt::scene::schemaDocs())
        if (before.find("<!-- keys: " + section.id + " -->") != std::string::npos)
          shown.insert(section.id);
      if (after == before) continue;
      if (mode == "--write") {
        gt::scene::writeTextFile(file, after);
        std::cout << "updated " << file.string() << "\n";
      } else {
        std::cerr << file.string() << ": the key tables differ from scene/scene_schema.cpp\n";
        stale = true;
      }
    }
    for (const auto& section : gt::scene::schemaDocs())
      if (!shown.contains(section.id)) {
        std::cerr << "section " << section.id << " (" << section.heading
                  << ") has no <!-- keys: " << section.id << " --> block in any file\n";
        stale = true;
      }
    if (stale && mode == "--check")
      std::cerr << "run: build/bin/scene_docs --write docs/scene-format.md docs/data-sources.md "
                   "docs/figures.md\n";
    return stale && mode == "--check" ? 1 : 0;
  } catch (const std::exception& e) {
    std::cerr << "scene_docs: " << e.what() << "\n";
    return 2;
  }
}
