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

bool Parse(const std::string& text, Node* root, ParseError* error, const Limits* limits) {
  yaml_parser_t parser;
  yaml_parser_initialize(&parser);
  yaml_parser_set_input_string(&parser, reinterpret_cast<const unsigned char*>(text.data()),
                               text.size());
  struct Open {
    Node node;
    bool key_next = true;  // a mapping's next node is a key
    bool counted = false;  // limits->list_key's value: its entries are counted
  };
  long counted_entries = 0, nodes = 0;
  const auto refuse = [&](const yaml_mark_t& mark, const std::string& problem) {
    error->mark = MarkOf(mark);
    error->problem = problem;
    error->limit = true;
    return false;
  };
  std::vector<Open> open;
  std::map<std::string, Node> anchors;
  std::vector<Node> pending_keys;  // keys whose values come next, innermost last
  bool done = false, ok = true;
  *root = Node();
  // Checks the limits for a node about to start at `mark`: false when one is passed.
  const auto within_limits = [&](const yaml_mark_t& mark) {
    if (!limits) return true;
    if (++nodes > limits->max_nodes) {
      return refuse(mark, "the document holds more than " + std::to_string(limits->max_nodes) +
                              " values; no scene is this large");
    }
    if (open.empty()) return true;
    const Open& parent = open.back();
    const bool is_value = !TreeBuilder::IsMapNode(parent.node) || !parent.key_next;
    if (parent.counted && is_value && ++counted_entries > limits->max_entries) {
      return refuse(mark, limits->list_key + ": lists more than " +
                              std::to_string(limits->max_entries) + " " + limits->entries_text);
    }
    return true;
  };
  // Adds a finished node to the collection it is in, or makes it the document.
  const auto add = [&](Node node) {
    if (open.empty()) {
      if (!*root) *root = node;
      return;
    }
    Open& parent = open.back();
    std::vector<Entry>& entries = TreeBuilder::EntriesOf(parent.node);
    if (!TreeBuilder::IsMapNode(parent.node)) {
      entries.push_back({std::move(node), Node()});
    } else if (parent.key_next) {
      pending_keys.push_back(std::move(node));
      parent.key_next = false;
    } else {
      entries.push_back({std::move(pending_keys.back()), std::move(node)});
      pending_keys.pop_back();
      parent.key_next = true;
    }
  };
  while (!done) {
    yaml_event_t event;
    if (!yaml_parser_parse(&parser, &event)) {
      error->mark = MarkOf(parser.problem_mark);
      error->problem = parser.problem ? parser.problem : "not valid YAML";
      if (parser.context) error->problem = std::string(parser.context) + ": " + error->problem;
      ok = false;
      break;
    }
    const auto anchor_of = [](const yaml_char_t* anchor) {
      return anchor ? std::string(reinterpret_cast<const char*>(anchor)) : std::string();
    };
    switch (event.type) {
      case YAML_SCALAR_EVENT: {
        if (!within_limits(event.start_mark)) {
          ok = false;
          done = true;
          break;
        }
        std::string value(reinterpret_cast<const char*>(event.data.scalar.value),
                          event.data.scalar.length);
        const bool plain = event.data.scalar.style == YAML_PLAIN_SCALAR_STYLE;
        const bool null = plain && IsNullText(value) && !event.data.scalar.tag;
        auto data = TreeBuilder::Make(null ? Node::Type::kNull : Node::Type::kScalar,
                                      event.start_mark);
        if (!null) data->scalar = std::move(value);
        Node node = TreeBuilder::Wrap(std::move(data));
        const std::string anchor = anchor_of(event.data.scalar.anchor);
        if (!anchor.empty()) anchors[anchor] = node;
        add(std::move(node));
        break;
      }
      case YAML_ALIAS_EVENT: {
        if (!within_limits(event.start_mark)) {
          ok = false;
          done = true;
          break;
        }
        const auto found = anchors.find(anchor_of(event.data.alias.anchor));
        if (found == anchors.end()) {
          error->mark = MarkOf(event.start_mark);
          error->problem = "unknown anchor *" + anchor_of(event.data.alias.anchor);
          ok = false;
          done = true;
        } else if (std::any_of(open.begin(), open.end(), [&](const Open& each) {
                     return each.node.Is(found->second);
                   })) {
          // A node that holds itself: no finite document, and a tree that never frees itself.
          error->mark = MarkOf(event.start_mark);
          error->problem = "*" + anchor_of(event.data.alias.anchor) +
                           " refers to a mapping or list it is inside of (a recursive alias)";
          ok = false;
          done = true;
        } else {
          add(found->second);
        }
        break;
      }
      case YAML_SEQUENCE_START_EVENT:
      case YAML_MAPPING_START_EVENT: {
        const bool map = event.type == YAML_MAPPING_START_EVENT;
        if (!within_limits(event.start_mark)) {
          ok = false;
          done = true;
          break;
        }
        if (open.size() >= kMaxDepth) {
          error->mark = MarkOf(event.start_mark);
          error->problem = "nested more than " + std::to_string(kMaxDepth) + " levels deep";
          ok = false;
          done = true;
          break;
        }
        Node node = TreeBuilder::Wrap(
            TreeBuilder::Make(map ? Node::Type::kMap : Node::Type::kSequence, event.start_mark));
        const std::string anchor =
            anchor_of(map ? event.data.mapping_start.anchor : event.data.sequence_start.anchor);
        if (!anchor.empty()) anchors[anchor] = node;
        // The value of the top-level key limits->list_key.
        const bool counted = limits && open.size() == 1 && TreeBuilder::IsMapNode(open[0].node) &&
                             !open[0].key_next && !pending_keys.empty() &&
                             pending_keys.back().Scalar() == limits->list_key;
        open.push_back({std::move(node), true, counted});
        break;
      }
      case YAML_SEQUENCE_END_EVENT:
      case YAML_MAPPING_END_EVENT: {
        Node node = std::move(open.back().node);
        open.pop_back();
        add(std::move(node));
        break;
      }
      case YAML_DOCUMENT_END_EVENT:
      case YAML_STREAM_END_EVENT:
        done = true;  // the first document only
        break;
      default:
        break;
    }
    yaml_event_delete(&event);
  }
  yaml_parser_delete(&parser);
  if (ok && !*root) *root = TreeBuilder::Wrap(TreeBuilder::Make(Node::Type::kNull, {}));  // empty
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
  if (begin == end || !(std::isdigit(static_cast<unsigned char>(*begin)) || *begin == '-' ||
                        *begin == '.')) {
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
