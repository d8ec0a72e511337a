#include "input/yaml_tree.h"

#include <yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>

namespace formation::yaml {

struct Node::Data {
  Type type = Type::kNull;
  Mark mark;
  std::string scalar;
  std::vector<Entry> entries;  // a mapping's (key, value), or a list's (item, -)
};

namespace {

const std::string& EmptyText() {
  static const std::string empty;
  return empty;
}

const std::vector<Entry>& NoEntries() {
  static const std::vector<Entry> none;
  return none;
}

// Deeper than any document of the project, and shallow enough that the recursive parts
// (copies, destruction) never run out of stack.
constexpr size_t kMaxDepth = 200;

Mark MarkOf(const yaml_mark_t& mark) {
  return {static_cast<int>(mark.line), static_cast<int>(mark.column)};
}

// What YAML 1.2's core schema reads as null, written plain.
bool IsNullText(const std::string& text) {
  return text.empty() || text == "~" || text == "null" || text == "Null" || text == "NULL";
}

}  // namespace

Node Node::NewMap() {
  auto data = std::make_shared<Data>();
  data->type = Type::kMap;
  return Node(std::move(data));
}

Node Node::NewScalar(std::string text, Mark mark) {
  auto data = std::make_shared<Data>();
  data->type = Type::kScalar;
  data->scalar = std::move(text);
  data->mark = mark;
  return Node(std::move(data));
}

Node::Type Node::type() const { return data_ ? data_->type : Type::kUndefined; }

const std::string& Node::Scalar() const {
  return data_ && data_->type == Type::kScalar ? data_->scalar : EmptyText();
}

Mark Node::mark() const { return data_ ? data_->mark : Mark{}; }

size_t Node::size() const {
  return data_ && (data_->type == Type::kMap || data_->type == Type::kSequence)
             ? data_->entries.size()
             : 0;
}

Node Node::operator[](const std::string& key) const {
  if (!data_ || data_->type != Type::kMap) return Node();
  for (const Entry& entry : data_->entries) {
    if (entry.first.IsScalar() && entry.first.Scalar() == key) return entry.second;
  }
  return Node();
}

Node Node::operator[](size_t index) const {
  if (!data_ || data_->type != Type::kSequence || index >= data_->entries.size()) return Node();
  return data_->entries[index].first;
}

const std::vector<Entry>& Node::entries() const {
  return data_ && (data_->type == Type::kMap || data_->type == Type::kSequence) ? data_->entries
                                                                                : NoEntries();
}

void Node::Set(const std::string& key, Node value) {
  if (!data_ || data_->type != Type::kMap) return;
  for (Entry& entry : data_->entries) {
    if (entry.first.IsScalar() && entry.first.Scalar() == key) {
      entry.second = std::move(value);
      return;
    }
  }
  data_->entries.push_back({NewScalar(key), std::move(value)});
}

void Node::SetItem(size_t index, Node value) {
  if (!data_ || data_->type != Type::kSequence || index >= data_->entries.size()) return;
  data_->entries[index].first = std::move(value);
}

void Node::Remove(const std::string& key) {
  if (!data_ || data_->type != Type::kMap) return;
  std::vector<Entry>& entries = data_->entries;
  std::vector<Entry> kept;
  kept.reserve(entries.size());
  for (Entry& entry : entries) {
    if (!(entry.first.IsScalar() && entry.first.Scalar() == key)) kept.push_back(std::move(entry));
  }
  entries = std::move(kept);
}

void Node::Append(Node key, Node value) {
  if (!data_ || data_->type != Type::kMap) return;
  data_->entries.push_back({std::move(key), std::move(value)});
}

Node Node::Clone() const {
  if (!data_) return Node();
  if (data_->type != Type::kMap && data_->type != Type::kSequence) return *this;
  auto data = std::make_shared<Data>(*data_);
  for (Entry& entry : data->entries) {
    entry.first = entry.first.Clone();
    entry.second = entry.second.Clone();
  }
  return Node(std::move(data));
}

// Builds the tree from libyaml's events.
class TreeBuilder {
 public:
  static std::shared_ptr<Node::Data> Make(Node::Type type, const yaml_mark_t& mark) {
    auto data = std::make_shared<Node::Data>();
    data->type = type;
    data->mark = MarkOf(mark);
    return data;
  }
  static Node Wrap(std::shared_ptr<Node::Data> data) { return Node(std::move(data)); }
  static std::vector<Entry>& EntriesOf(Node& node) { return node.data_->entries; }
  static bool IsMapNode(const Node& node) { return node.data_->type == Node::Type::kMap; }
};

// libyaml's events of one document, as a tree. Each handler returns false to stop, with
// `error` set.
class EventReader {
 public:
  EventReader(Node* root, ParseError* error, const Limits* limits)
      : root_(root), error_(error), limits_(limits) {
    *root_ = Node();
  }

  // The event's node added; false (with the error set) to stop.
  bool Read(const yaml_event_t& event) {
    switch (event.type) {
      case YAML_SCALAR_EVENT:
        return WithinLimits(event.start_mark) && OnScalar(event);
      case YAML_ALIAS_EVENT:
        return WithinLimits(event.start_mark) && OnAlias(event);
      case YAML_SEQUENCE_START_EVENT:
      case YAML_MAPPING_START_EVENT:
        return WithinLimits(event.start_mark) && OnCollectionStart(event);
      case YAML_SEQUENCE_END_EVENT:
      case YAML_MAPPING_END_EVENT: {
        Node node = std::move(open_.back().node);
        open_.pop_back();
        Add(std::move(node));
        return true;
      }
      default:
        return true;
    }
  }

  // An empty document is a null.
  void Finish() {
    if (!*root_) *root_ = TreeBuilder::Wrap(TreeBuilder::Make(Node::Type::kNull, {}));
  }

 private:
  struct Open {
    Node node;
    bool key_next = true;  // a mapping's next node is a key
    bool counted = false;  // limits->list_key's value: its entries are counted
  };

  static std::string AnchorOf(const yaml_char_t* anchor) {
    return anchor ? std::string(reinterpret_cast<const char*>(anchor)) : std::string();
  }

  bool Fail(const yaml_mark_t& mark, const std::string& problem) {
    error_->mark = MarkOf(mark);
    error_->problem = problem;
    return false;
  }

  bool Refuse(const yaml_mark_t& mark, const std::string& problem) {
    error_->limit = true;
    return Fail(mark, problem);
  }

  // Checks the limits for a node about to start at `mark`: false when one is passed.
  bool WithinLimits(const yaml_mark_t& mark) {
    if (!limits_) return true;
    if (++nodes_ > limits_->max_nodes) {
      return Refuse(mark, "the document holds more than " + std::to_string(limits_->max_nodes) +
                              " values; no scene is this large");
    }
    if (open_.empty()) return true;
    const Open& parent = open_.back();
    const bool is_value = !TreeBuilder::IsMapNode(parent.node) || !parent.key_next;
    if (parent.counted && is_value && ++counted_entries_ > limits_->max_entries) {
      return Refuse(mark, limits_->list_key + ": lists more than " +
                              std::to_string(limits_->max_entries) + " " + limits_->entries_text);
    }
    return true;
  }

  // Adds a finished node to the collection it is in, or makes it the document.
  void Add(Node node) {
    if (open_.empty()) {
      if (!*root_) *root_ = node;
      return;
    }
    Open& parent = open_.back();
    std::vector<Entry>& entries = TreeBuilder::EntriesOf(parent.node);
    if (!TreeBuilder::IsMapNode(parent.node)) {
      entries.push_back({std::move(node), Node()});
    } else if (parent.key_next) {
      pending_keys_.push_back(std::move(node));
      parent.key_next = false;
    } else {
      entries.push_back({std::move(pending_keys_.back()), std::move(node)});
      pending_keys_.pop_back();
      parent.key_next = true;
    }
  }

  bool OnScalar(const yaml_event_t& event) {
    std::string value(reinterpret_cast<const char*>(event.data.scalar.value),
                      event.data.scalar.length);
    const bool plain = event.data.scalar.style == YAML_PLAIN_SCALAR_STYLE;
    const bool null = plain && IsNullText(value) && !event.data.scalar.tag;
    auto data = TreeBuilder::Make(null ? Node::Type::kNull : Node::Type::kScalar, event.start_mark);
    if (!null) data->scalar = std::move(value);
    Node node = TreeBuilder::Wrap(std::move(data));
    const std::string anchor = AnchorOf(event.data.scalar.anchor);
    if (!anchor.empty()) anchors_[anchor] = node;
    Add(std::move(node));
    return true;
  }

  bool OnAlias(const yaml_event_t& event) {
    const std::string anchor = AnchorOf(event.data.alias.anchor);
    const auto found = anchors_.find(anchor);
    if (found == anchors_.end()) return Fail(event.start_mark, "unknown anchor *" + anchor);
    if (std::any_of(open_.begin(), open_.end(),
                    [&](const Open& each) { return each.node.Is(found->second); })) {
      // A node that holds itself: no finite document, and a tree that never frees itself.
      return Fail(
          event.start_mark,
          "*" + anchor + " refers to a mapping or list it is inside of (a recursive alias)");
    }
    Add(found->second);
    return true;
  }

  bool OnCollectionStart(const yaml_event_t& event) {
    const bool map = event.type == YAML_MAPPING_START_EVENT;
    if (open_.size() >= kMaxDepth) {
      return Fail(event.start_mark,
                  "nested more than " + std::to_string(kMaxDepth) + " levels deep");
    }
    Node node = TreeBuilder::Wrap(
        TreeBuilder::Make(map ? Node::Type::kMap : Node::Type::kSequence, event.start_mark));
    const std::string anchor =
        AnchorOf(map ? event.data.mapping_start.anchor : event.data.sequence_start.anchor);
    if (!anchor.empty()) anchors_[anchor] = node;
    // The value of the top-level key limits->list_key.
    const bool counted = limits_ && open_.size() == 1 && TreeBuilder::IsMapNode(open_[0].node) &&
                         !open_[0].key_next && !pending_keys_.empty() &&
                         pending_keys_.back().Scalar() == limits_->list_key;
    open_.push_back({std::move(node), true, counted});
    return true;
  }

  Node* root_;
  ParseError* error_;
  const Limits* limits_;
  std::vector<Open> open_;
  std::map<std::string, Node> anchors_;
  std::vector<Node> pending_keys_;  // keys whose values come next, innermost last
  long counted_entries_ = 0, nodes_ = 0;
};

bool Parse(const std::string& text, Node* root, ParseError* error, const Limits* limits) {
  yaml_parser_t parser;
  yaml_parser_initialize(&parser);
  yaml_parser_set_input_string(&parser, reinterpret_cast<const unsigned char*>(text.data()),
                               text.size());
  EventReader reader(root, error, limits);
  bool ok = true;
  for (bool done = false; !done;) {
    yaml_event_t event;
    if (!yaml_parser_parse(&parser, &event)) {
      error->mark = MarkOf(parser.problem_mark);
      error->problem = parser.problem ? parser.problem : "not valid YAML";
      if (parser.context) error->problem = std::string(parser.context) + ": " + error->problem;
      ok = false;
      break;
    }
    ok = reader.Read(event);
    // The first document only.
    done = !ok || event.type == YAML_DOCUMENT_END_EVENT || event.type == YAML_STREAM_END_EVENT;
    yaml_event_delete(&event);
  }
  yaml_parser_delete(&parser);
  if (ok) reader.Finish();
  return ok;
}

namespace {

void AppendFlow(const Node& node, std::string* out) {
  switch (node.type()) {
    case Node::Type::kUndefined:
    case Node::Type::kNull:
      *out += "~";
      return;
    case Node::Type::kScalar: {
      const std::string& text = node.Scalar();
      bool plain = !text.empty() && !IsNullText(text) && text[0] != '-' && text[0] != '.';
      double number = 0.0;
      plain = plain || DecodeNumber(text, &number);
      for (const char c : text) {
        plain = plain && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' ||
                          c == '-' || c == '+');
      }
      if (plain) {
        *out += text;
        return;
      }
      *out += DoubleQuoted(text);
      return;
    }
    case Node::Type::kSequence:
    case Node::Type::kMap: {
      const bool map = node.IsMap();
      *out += map ? '{' : '[';
      bool first = true;
      for (const Entry& entry : node) {
        if (!first) *out += ", ";
        first = false;
        AppendFlow(entry.first, out);
        if (map) {
          *out += ": ";
          AppendFlow(entry.second, out);
        }
      }
      *out += map ? '}' : ']';
      return;
    }
  }
}

}  // namespace

std::string DoubleQuoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else if (byte < 0x20 || byte == 0x7f) {
      char escape[8];
      std::snprintf(escape, sizeof(escape), "\\x%02X", byte);
      out += escape;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string FlowText(const Node& node) {
  std::string text;
  AppendFlow(node, &text);
  return text;
}

bool DecodeNumber(const std::string& text, double* value) {
  if (text == ".inf" || text == ".Inf" || text == ".INF" || text == "+.inf" || text == "+.Inf" ||
      text == "+.INF") {
    *value = HUGE_VAL;
    return true;
  }
  if (text == "-.inf" || text == "-.Inf" || text == "-.INF") {
    *value = -HUGE_VAL;
    return true;
  }
  if (text == ".nan" || text == ".NaN" || text == ".NAN") {
    *value = NAN;
    return true;
  }
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+') ++begin;
  // Digits, a point or a sign first: from_chars also reads "inf" and "nan", which YAML does not.
  if (begin == end ||
      !(std::isdigit(static_cast<unsigned char>(*begin)) || *begin == '-' || *begin == '.')) {
    return false;
  }
  double parsed = 0.0;
  const auto result = std::from_chars(begin, end, parsed);
  if (result.ptr != end || result.ec == std::errc::invalid_argument) return false;
  if (result.ec == std::errc::result_out_of_range) return false;
  *value = parsed;
  return true;
}

}  // namespace formation::yaml
