#pragma once
// Limits a document must keep before it is built into a tree: yaml-cpp spends ~60 µs and
// ~7 KB per robot building one, so a document of 10^6 followers took a minute and 7 GB before
// its robot count was seen. libyaml streams the document's events without building anything
// and stops at the first limit passed, so a refusal costs what was read up to there.

#include <string>

namespace formation {

struct DocumentLimits {
  std::string list_key;  ///< the top-level key whose entries are counted ("followers")
  long max_entries = 0;  ///< at most this many entries under it (a list's items or a map's keys)
  long max_nodes = 0;    ///< at most this many scalars, lists and mappings in the document
  /// Describes the limit of `list_key` for the message ("robots; at most 100000 ...").
  std::string entries_text;
};

/// Throws InputError ("SOURCE:LINE:COL: followers: lists more than ...") when `text` passes a
/// limit. A document libyaml cannot parse is left to the full parser, whose message it keeps.
void CheckDocumentLimits(const std::string& text, const std::string& source,
                         const DocumentLimits& limits);

}  // namespace formation
