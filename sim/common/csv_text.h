#pragma once
// Names and text from the user's files (label names, joint names) in hapnav's CSV tables
// (docs/scenarios.md, "Names in tables"). A column name is an identifier: one header line of plain
// fields that every CSV reader, spreadsheet and data-frame library takes as it is. A text value
// keeps the user's text exactly, quoted as RFC 4180 says when it must be.

#include <string>
#include <vector>

namespace hapnav::sim {

/// `prefix` + `name` with every byte of `name` that is not an ASCII letter, digit or `_` replaced
/// by `_` (spaces, commas, `#`, quotes, line breaks, bytes of non-ASCII letters): "depth_" +
/// "nerve, left\n#2" → "depth_nerve__left__2".
std::string ColumnName(const std::string& prefix, const std::string& name);

/// Makes the names of `columns` distinct, in order: a name already taken gets the first free
/// suffix of `_2`, `_3`, … ("depth_a_b" twice → "depth_a_b", "depth_a_b_2").
void MakeColumnsUnique(std::vector<std::string>& columns);

/// `text` as one CSV field: as it is when it holds no `,`, `"`, CR or LF, else in double quotes
/// with each `"` doubled (RFC 4180).
std::string CsvField(const std::string& text);

}  // namespace hapnav::sim
