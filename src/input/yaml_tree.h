#pragma once
// The YAML documents of the project (scenes, sweeps, robot models) as a small tree, parsed by
// libyaml. Each node keeps where it was written, for messages. It replaces yaml-cpp's trees,
// whose scanner and node graph made a 10 000-robot scene take 1.5 s to read (0.7 s to build
// the tree, 0.8 s to look keys up in it); libyaml's events cost 0.13 s for it.
//
// The interface is the part of yaml-cpp's the readers used: a node is a null, a scalar, a list
// or a mapping (keys and values in file order, duplicates kept for the reader to refuse);
// copies of a Node share it (an alias is the node of its anchor); Clone makes a copy of its own.

#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace formation::yaml {

/// Where a node starts in its text, from 0; line −1 for a node made by the program.
struct Mark {
  int line = -1;
  int column = -1;
};

class Node;

/// An entry of a mapping; iterating a list gives entries whose `first` is the item.
struct Entry;

class Node {
 public:
  enum class Type { kUndefined, kNull, kScalar, kSequence, kMap };

  Node() = default;  ///< undefined: what a missing key gives; false in a condition
  static Node NewMap();
  static Node NewScalar(std::string text, Mark mark = {});

  explicit operator bool() const { return data_ != nullptr; }
  Type type() const;
  bool IsNull() const { return type() == Type::kNull; }
  bool IsScalar() const { return type() == Type::kScalar; }
  bool IsSequence() const { return type() == Type::kSequence; }
  bool IsMap() const { return type() == Type::kMap; }
  /// A scalar's text ("" for anything else).
  const std::string& Scalar() const;
  Mark mark() const;
  /// Entries of a mapping, items of a list, 0 otherwise.
  size_t size() const;

  /// The value of the first entry whose key is the scalar `key`; undefined if none (or not a
  /// mapping).
  Node operator[](const std::string& key) const;
  Node operator[](const char* key) const { return (*this)[std::string(key)]; }
  /// A list's item; undefined past its end.
  Node operator[](size_t index) const;
  Node operator[](int index) const { return (*this)[static_cast<size_t>(index)]; }

  /// Iteration over a mapping's entries (key, value) or a list's items (as `first`).
  const std::vector<Entry>& entries() const;
  std::vector<Entry>::const_iterator begin() const { return entries().begin(); }
  std::vector<Entry>::const_iterator end() const { return entries().end(); }

  /// Sets `key` of this mapping to `value` (replacing its first entry, else appending).
  void Set(const std::string& key, Node value);
  /// Sets item `index` (< size()) of this list.
  void SetItem(size_t index, Node value);
  /// Appends the entry (key, value) to this mapping, whose keys the caller knows lack `key`.
  void Append(Node key, Node value);
  /// Removes every entry of this mapping whose key is `key`.
  void Remove(const std::string& key);
  /// A copy whose mappings and lists are its own, so that setting a key in it changes nothing
  /// else. Scalars, which nothing changes in place, are shared.
  Node Clone() const;

  /// True when both are the same node (an alias and its anchor).
  bool Is(const Node& other) const { return data_ == other.data_; }
  /// What Is() compares, for sets of nodes seen.
  const void* identity() const { return data_.get(); }

 private:
  struct Data;
  explicit Node(std::shared_ptr<Data> data) : data_(std::move(data)) {}
  friend class TreeBuilder;
  std::shared_ptr<Data> data_;
};

struct Entry {
  Node first;
  Node second;
  operator const Node&() const { return first; }  // a list's item
};

/// A document that is not valid YAML, or passes a limit: where and why (libyaml's words).
struct ParseError {
  Mark mark;
  std::string problem;
  bool limit = false;  ///< valid YAML, but past a Limits
};

/// What a document may hold, checked while it is read, so that a refusal costs what was read
/// up to there: a tree of 10^6 robots takes seconds and gigabytes to build before it could be
/// counted.
struct Limits {
  std::string list_key;  ///< the top-level key whose entries are counted ("followers")
  long max_entries = 0;  ///< entries under it at most (a list's items or a mapping's keys)
  long max_nodes = 0;    ///< scalars, lists and mappings in the document at most
  std::string entries_text;  ///< after "lists more than N ", e.g. "robots; at most ..."
};

/// Parses the first document of `text`; a null node for an empty one. Returns false and
/// `*error` for text that is not YAML or passes `limits`.
bool Parse(const std::string& text, Node* root, ParseError* error, const Limits* limits = nullptr);

/// `text` as a YAML double-quoted scalar: quotes and backslashes escaped, line breaks and tabs
/// as \n \r \t, other control characters as \xNN.
std::string DoubleQuoted(const std::string& text);

/// The node as one line of flow YAML that Parse reads back to the same tree ("{a: 1, b: [x,
/// \"2*sin(t)\"]}"): scalars plain when they are simple words or numbers, else quoted.
std::string FlowText(const Node& node);

/// Reads a scalar as YAML reads a number: decimals (a sign, digits, a point, an exponent),
/// .inf, -.inf and .nan. False for anything else.
bool DecodeNumber(const std::string& text, double* value);

}  // namespace formation::yaml
