// The specification's machine-checked parts (spec/README.md) against the code's tables:
//   (a) the syntax tables of clause 7.3 (```syntax blocks) against lib/syntax_elements.def,
//   (b) Table 7-1 against the def's descriptors and static ranges,
//   (c) Table 9-1 against kContextSets,
//   (d) Tables 9-2 and 9-3 (```rangeTabLPS and ```transIdx blocks) against the CABAC tables.
// A change on either side without the other fails here, naming the row that differs.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "cabac_tables.h"
#include "contexts.h"
#include "syntax.h"
#include "vertex_map.h"

namespace {

namespace fs = std::filesystem;
using namespace d3dmc;

struct Line {
  std::string where;  // "spec/07a-syntax.md:123"
  std::string text;
};

struct Block {
  std::string info;  // the fence's info string
  Line fence;        // the opening fence
  std::vector<Line> lines;
};

struct Spec {
  std::vector<Line> prose;  // lines outside fenced blocks
  std::vector<Block> blocks;
  std::vector<std::string> files;
  std::string error;
};

std::string trim(const std::string& s) {
  const size_t begin = s.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  const size_t end = s.find_last_not_of(" \t");
  return s.substr(begin, end - begin + 1);
}

Spec load_spec() {
  Spec spec;
  const fs::path root = fs::path(D3DMC_SOURCE_DIR) / "spec";
  std::error_code ec;
  if (!fs::is_directory(root, ec)) {
    spec.error = root.string() + " is not a directory";
    return spec;
  }
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(root))
    if (entry.is_regular_file() && entry.path().extension() == ".md") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) spec.error = "no .md files under " + root.string();
  const std::regex fence(R"(^ {0,3}```\s*([^`\s]*)\s*$)");
  for (const fs::path& file : files) {
    const std::string name = "spec/" + fs::relative(file, root).generic_string();
    spec.files.push_back(name);
    std::ifstream in(file);
    if (!in) {
      spec.error = "cannot read " + file.string();
      return spec;
    }
    std::string text;
    int number = 0;
    Block* open = nullptr;
    while (std::getline(in, text)) {
      ++number;
      if (!text.empty() && text.back() == '\r') text.pop_back();
      const Line line{name + ":" + std::to_string(number), text};
      std::smatch m;
      if (std::regex_match(text, m, fence)) {
        if (open == nullptr) {
          spec.blocks.push_back(Block{m[1].str(), line, {}});
          open = &spec.blocks.back();
          continue;
        }
        if (m[1].str().empty()) {
          open = nullptr;
          continue;
        }
      }
      if (open) open->lines.push_back(line);
      else spec.prose.push_back(line);
    }
    if (open) {
      spec.error = open->fence.where + ": fenced block not closed";
      return spec;
    }
  }
  return spec;
}

const Spec& spec() {
  static const Spec loaded = load_spec();
  return loaded;
}

#define ASSERT_SPEC_LOADED() ASSERT_TRUE(spec().error.empty()) << spec().error

// ---------------------------------------------------------------------------------------------
// (a) syntax tables

struct SyntaxElementLine {
  std::string name;
  std::string descriptor;
  std::string where;
};

struct SyntaxStructure {
  std::string name;
  std::string where;
  std::vector<SyntaxElementLine> elements;  // every element line, in order
};

// Parses every ```syntax block; malformed lines are reported as failures.
std::vector<SyntaxStructure> syntax_structures() {
  const std::regex header(R"(^([a-z][a-z0-9_]*)\s*\(.*\)\s*\{$)");
  const std::regex descriptor_like(R"(^(u|ue|se|f|b|ae|i|me|te|ce)\([^()\s]*\)$)");
  const std::regex descriptor(R"(^(u\([1-9][0-9]*\)|u\(v\)|ue\(v\)|se\(v\)|f\([1-9][0-9]*\)|b\(8\)|ae\(v\))$)");
  const std::regex element(R"(^\s+([a-z][a-z0-9_]*)\s*(\[.*\])?\s+(\S+)$)");
  std::vector<SyntaxStructure> out;
  for (const Block& block : spec().blocks) {
    if (block.info != "syntax") continue;
    std::vector<Line> lines;
    for (const Line& line : block.lines)
      if (!trim(line.text).empty()) lines.push_back(line);
    if (lines.empty()) {
      ADD_FAILURE() << block.fence.where << ": empty syntax block";
      continue;
    }
    std::smatch m;
    const std::string first = trim(lines.front().text);
    if (!std::regex_match(first, m, header)) {
      ADD_FAILURE() << lines.front().where << ": a syntax block must start with \"name( ... ) {\", not \"" << first
                    << "\"";
      continue;
    }
    SyntaxStructure structure{m[1].str(), lines.front().where, {}};
    if (trim(lines.back().text) != "}")
      ADD_FAILURE() << lines.back().where << ": syntax block of " << structure.name << " must end with \"}\"";
    for (size_t i = 1; i + 1 < lines.size(); ++i) {
      std::string text = lines[i].text;
      const size_t comment = text.find("//");
      if (comment != std::string::npos) text.erase(comment);
      while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.pop_back();
      if (trim(text).empty()) continue;
      const size_t space = text.find_last_of(" \t");
      const std::string last = space == std::string::npos ? trim(text) : text.substr(space + 1);
      if (!std::regex_match(last, descriptor_like)) continue;  // if / for / while / } / a call
      if (!std::regex_match(last, descriptor)) {
        ADD_FAILURE() << lines[i].where << ": unknown descriptor " << last;
        continue;
      }
      if (!std::regex_match(text, m, element)) {
        ADD_FAILURE() << lines[i].where << ": malformed syntax element line \"" << trim(text) << "\"";
        continue;
      }
      structure.elements.push_back({m[1].str(), m[3].str(), lines[i].where});
    }
    out.push_back(std::move(structure));
  }
  return out;
}

struct DefRow {
  std::string name;
  std::string descriptor;
};

// The def's rows per structure, in def order; structures in order of first appearance.
std::vector<std::pair<std::string, std::vector<DefRow>>> def_structures() {
  std::vector<std::pair<std::string, std::vector<DefRow>>> out;
  for (int i = 0; i < syntax_element_count(); ++i) {
    const SyntaxElementInfo& row = info_by_index(i);
    auto it = std::find_if(out.begin(), out.end(), [&](const auto& s) { return s.first == row.structure; });
    if (it == out.end()) {
      out.push_back({row.structure, {}});
      it = out.end() - 1;
    }
    it->second.push_back({row.name, descriptor_text(row)});
  }
  return out;
}

// Elements in order of first appearance; a second appearance must have the same descriptor.
std::vector<SyntaxElementLine> first_appearances(const SyntaxStructure& structure) {
  std::vector<SyntaxElementLine> out;
  for (const SyntaxElementLine& e : structure.elements) {
    auto it = std::find_if(out.begin(), out.end(), [&](const SyntaxElementLine& o) { return o.name == e.name; });
    if (it == out.end()) out.push_back(e);
    else if (it->descriptor != e.descriptor)
      ADD_FAILURE() << e.where << ": " << e.name << " is " << e.descriptor << " here but " << it->descriptor
                    << " at " << it->where;
  }
  return out;
}

TEST(SpecTables, SyntaxTablesMatchTheDef) {
  ASSERT_SPEC_LOADED();
  const std::vector<SyntaxStructure> structures = syntax_structures();
  const auto def = def_structures();
  std::set<std::string> def_names;
  for (const auto& [name, rows] : def) def_names.insert(name);

  for (const auto& [name, rows] : def) {
    std::vector<const SyntaxStructure*> blocks;
    for (const SyntaxStructure& s : structures)
      if (s.name == name) blocks.push_back(&s);
    if (blocks.size() != 1) {
      std::string where;
      for (const SyntaxStructure* s : blocks) where += " " + s->where;
      ADD_FAILURE() << "structure " << name << " of lib/syntax_elements.def has " << blocks.size()
                    << " syntax blocks in spec/ (one expected):" << where;
      continue;
    }
    const std::vector<SyntaxElementLine> spec_rows = first_appearances(*blocks.front());
    const size_t n = std::max(spec_rows.size(), rows.size());
    for (size_t i = 0; i < n; ++i) {
      const std::string spec_row =
          i < spec_rows.size() ? spec_rows[i].name + " " + spec_rows[i].descriptor + " (" + spec_rows[i].where + ")"
                               : "(nothing)";
      const std::string def_row = i < rows.size() ? rows[i].name + " " + rows[i].descriptor : "(nothing)";
      const bool same = i < spec_rows.size() && i < rows.size() && spec_rows[i].name == rows[i].name &&
                        spec_rows[i].descriptor == rows[i].descriptor;
      EXPECT_TRUE(same) << "syntax structure " << name << ", element " << i << ": spec has " << spec_row
                        << ", lib/syntax_elements.def has " << def_row;
    }
  }
  // A structure the def does not know (p_mesh, end_of_stream) may only invoke other structures.
  for (const SyntaxStructure& s : structures) {
    if (def_names.count(s.name)) continue;
    for (const SyntaxElementLine& e : s.elements)
      ADD_FAILURE() << e.where << ": syntax element " << e.name << " in structure " << s.name
                    << ", which has no rows in lib/syntax_elements.def";
  }
}

TEST(SpecTables, EveryDefElementAppearsInASyntaxTable) {
  ASSERT_SPEC_LOADED();
  const std::vector<SyntaxStructure> structures = syntax_structures();
  for (int i = 0; i < syntax_element_count(); ++i) {
    const SyntaxElementInfo& row = info_by_index(i);
    bool found = false;
    for (const SyntaxStructure& s : structures)
      if (s.name == row.structure)
        for (const SyntaxElementLine& e : s.elements) found |= e.name == row.name;
    EXPECT_TRUE(found) << "lib/syntax_elements.def element " << row.name << " (structure " << row.structure
                       << ") appears in no ```syntax block of " << row.structure << " in spec/";
  }
}

// ---------------------------------------------------------------------------------------------
// (b), (c) Markdown tables

struct TableRow {
  std::string where;
  std::vector<std::string> cells;
};

// The rows of the one Markdown table whose header row is exactly header.
std::vector<TableRow> find_table(const std::string& header) {
  const std::vector<Line>& prose = spec().prose;
  std::vector<size_t> found;
  for (size_t i = 0; i < prose.size(); ++i)
    if (trim(prose[i].text) == header) found.push_back(i);
  if (found.size() != 1) {
    ADD_FAILURE() << "spec/ has " << found.size() << " tables with the header row \"" << header << "\" (one expected)";
    return {};
  }
  const size_t head = found.front();
  const std::regex separator(R"(^\|(\s*:?-+:?\s*\|)+$)");
  if (head + 1 >= prose.size() || !std::regex_match(trim(prose[head + 1].text), separator)) {
    ADD_FAILURE() << prose[head].where << ": the header row is not followed by a |---| separator row";
    return {};
  }
  const size_t columns = size_t(std::count(header.begin(), header.end(), '|')) - 1;
  std::vector<TableRow> rows;
  for (size_t i = head + 2; i < prose.size(); ++i) {
    const std::string text = trim(prose[i].text);
    if (text.empty() || text.front() != '|') break;
    if (text.back() != '|') {
      ADD_FAILURE() << prose[i].where << ": table row does not end with |";
      continue;
    }
    TableRow row{prose[i].where, {}};
    size_t start = 1;
    for (size_t bar = text.find('|', start); bar != std::string::npos; bar = text.find('|', start)) {
      row.cells.push_back(trim(text.substr(start, bar - start)));
      start = bar + 1;
    }
    if (row.cells.size() != columns) {
      ADD_FAILURE() << prose[i].where << ": " << row.cells.size() << " cells, " << columns << " expected";
      continue;
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

// A decimal integer cell ("-" stands for 0); false if the cell is not one.
bool parse_integer(const std::string& cell, int64_t* value) {
  if (cell == "-") {
    *value = 0;
    return true;
  }
  static const std::regex integer(R"(^-?(0|[1-9][0-9]{0,18})$)");
  if (!std::regex_match(cell, integer)) return false;
  *value = std::stoll(cell);
  return true;
}

TEST(SpecTables, Table7_1MatchesTheDef) {
  ASSERT_SPEC_LOADED();
  const std::vector<TableRow> rows = find_table("| Syntax element | Structure | Descriptor | Minimum | Maximum |");
  EXPECT_EQ(int(rows.size()), syntax_element_count())
      << "Table 7-1 has " << rows.size() << " rows, lib/syntax_elements.def " << syntax_element_count();
  const size_t n = std::min(rows.size(), size_t(syntax_element_count()));
  for (size_t i = 0; i < n; ++i) {
    const SyntaxElementInfo& def = info_by_index(int(i));
    const TableRow& row = rows[i];
    const std::string context = row.where + ": Table 7-1 row " + std::to_string(i) + " (" + row.cells[0] + ")";
    EXPECT_EQ(row.cells[0], def.name) << context << ": element name";
    EXPECT_EQ(row.cells[1], def.structure) << context << ": structure of " << def.name;
    EXPECT_EQ(row.cells[2], descriptor_text(def)) << context << ": descriptor of " << def.name;
    const bool f64 = def.descriptor == Descriptor::F64;
    for (int column : {3, 4}) {
      const std::string& cell = row.cells[size_t(column)];
      const int64_t expected = column == 3 ? def.min : def.max;
      const char* what = column == 3 ? "minimum" : "maximum";
      if (f64) {
        EXPECT_EQ(cell, "-") << context << ": the " << what << " of an f(64) element is written -";
        continue;
      }
      int64_t value = 0;
      if (!parse_integer(cell, &value)) {
        ADD_FAILURE() << context << ": " << what << " \"" << cell << "\" is not a decimal integer";
        continue;
      }
      EXPECT_EQ(value, expected) << context << ": " << what << " of " << def.name;
    }
  }
}

TEST(SpecTables, Table9_1MatchesTheContextSets) {
  ASSERT_SPEC_LOADED();
  const std::vector<TableRow> rows =
      find_table("| Syntax element | ctxIdx offset | Number of contexts | pStateIdx | valMPS |");
  EXPECT_EQ(int(rows.size()), kContextSetCount)
      << "Table 9-1 has " << rows.size() << " rows, kContextSets " << kContextSetCount;
  const size_t n = std::min(rows.size(), size_t(kContextSetCount));
  for (size_t i = 0; i < n; ++i) {
    const ContextSet& set = kContextSets[i];
    const TableRow& row = rows[i];
    const std::string context = row.where + ": Table 9-1 row " + std::to_string(i) + " (" + row.cells[0] + ")";
    EXPECT_EQ(row.cells[0], set.syntax_element) << context << ": syntax element";
    const int64_t expected[4] = {set.offset, set.count, set.init.p_state_idx, set.init.val_mps};
    const char* names[4] = {"ctxIdx offset", "number of contexts", "pStateIdx", "valMPS"};
    for (int c = 0; c < 4; ++c) {
      int64_t value = 0;
      const std::string& cell = row.cells[size_t(c) + 1];
      if (cell == "-" || !parse_integer(cell, &value)) {
        ADD_FAILURE() << context << ": " << names[c] << " \"" << cell << "\" is not a decimal integer";
        continue;
      }
      EXPECT_EQ(value, expected[c]) << context << ": " << names[c] << " of " << set.syntax_element;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// (d) CABAC engine tables

// The 64 lines "pStateIdx: v0 v1 ..." of the one block with this info string.
std::vector<std::vector<int>> state_table(const std::string& info, int values_per_line) {
  std::vector<const Block*> blocks;
  for (const Block& b : spec().blocks)
    if (b.info == info) blocks.push_back(&b);
  if (blocks.size() != 1) {
    ADD_FAILURE() << "spec/ has " << blocks.size() << " ```" << info << " blocks (one expected)";
    return {};
  }
  std::string pattern = R"(^\s*([0-9]+):)";
  for (int i = 0; i < values_per_line; ++i) pattern += R"(\s+([0-9]+))";
  const std::regex line_format(pattern + R"(\s*$)");
  std::vector<std::vector<int>> out;
  for (const Line& line : blocks.front()->lines) {
    if (trim(line.text).empty()) continue;
    std::smatch m;
    if (!std::regex_match(line.text, m, line_format)) {
      ADD_FAILURE() << line.where << ": not \"pStateIdx:\" followed by " << values_per_line << " numbers: \""
                    << line.text << "\"";
      continue;
    }
    const int index = std::stoi(m[1].str());
    if (index != int(out.size())) {
      ADD_FAILURE() << line.where << ": pStateIdx " << index << " where " << out.size() << " is expected";
      continue;
    }
    std::vector<int> values;
    for (int i = 0; i < values_per_line; ++i) values.push_back(std::stoi(m[size_t(i) + 2].str()));
    out.push_back(values);
  }
  EXPECT_EQ(int(out.size()), kCabacStateCount) << "```" << info << " block at " << blocks.front()->fence.where;
  return out;
}

TEST(SpecTables, Table9_2MatchesRangeTabLps) {
  ASSERT_SPEC_LOADED();
  const std::vector<std::vector<int>> table = state_table("rangeTabLPS", 4);
  for (size_t s = 0; s < table.size() && s < size_t(kCabacStateCount); ++s)
    for (int q = 0; q < 4; ++q)
      EXPECT_EQ(table[s][size_t(q)], int(kRangeTabLps[s][q]))
          << "Table 9-2 rangeTabLPS[ " << s << " ][ " << q << " ]";
}

TEST(SpecTables, Table9_3MatchesTransIdx) {
  ASSERT_SPEC_LOADED();
  const std::vector<std::vector<int>> table = state_table("transIdx", 2);
  for (size_t s = 0; s < table.size() && s < size_t(kCabacStateCount); ++s) {
    EXPECT_EQ(table[s][0], int(kTransIdxLps[s])) << "Table 9-3 transIdxLPS[ " << s << " ]";
    EXPECT_EQ(table[s][1], int(kTransIdxMps[s])) << "Table 9-3 transIdxMPS[ " << s << " ]";
  }
}

TEST(SpecTables, Table8_1MatchesTheVertexMapContextSets) {
  ASSERT_SPEC_LOADED();
  const std::vector<TableRow> rows =
      find_table("| Context set | ctxIdx offset | Number of contexts | pStateIdx | valMPS |");
  EXPECT_EQ(int(rows.size()), kMapContextSetCount)
      << "Table 8-1 has " << rows.size() << " rows, kMapContextSets " << kMapContextSetCount;
  const size_t n = std::min(rows.size(), size_t(kMapContextSetCount));
  int next_offset = 0;
  for (size_t i = 0; i < n; ++i) {
    const ContextSet& set = kMapContextSets[i];
    const TableRow& row = rows[i];
    const std::string context = row.where + ": Table 8-1 row " + std::to_string(i) + " (" + row.cells[0] + ")";
    EXPECT_EQ(row.cells[0], set.syntax_element) << context << ": context set";
    EXPECT_EQ(set.offset, next_offset) << context << ": the context sets leave a gap or overlap";
    next_offset = set.offset + set.count;
    const int64_t expected[4] = {set.offset, set.count, set.init.p_state_idx, set.init.val_mps};
    const char* names[4] = {"ctxIdx offset", "number of contexts", "pStateIdx", "valMPS"};
    for (int c = 0; c < 4; ++c) {
      int64_t value = 0;
      const std::string& cell = row.cells[size_t(c) + 1];
      if (!parse_integer(cell, &value)) {
        ADD_FAILURE() << context << ": " << names[c] << " \"" << cell << "\" is not a decimal integer";
        continue;
      }
      EXPECT_EQ(value, expected[c]) << context << ": " << names[c] << " of " << set.syntax_element;
    }
  }
  EXPECT_EQ(next_offset, kMapContextCount) << "the vertex map context sets do not cover all " << kMapContextCount;
}

}  // namespace
