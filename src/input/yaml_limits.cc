#include "input/yaml_limits.h"

#include <yaml.h>

#include <string>
#include <vector>

#include "common/error.h"

namespace formation {
namespace {

std::string Where(const std::string& source, const yaml_mark_t& mark) {
  return source + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

struct Parser {
  yaml_parser_t parser;
  Parser() { yaml_parser_initialize(&parser); }
  ~Parser() { yaml_parser_delete(&parser); }
  Parser(const Parser&) = delete;
  Parser& operator=(const Parser&) = delete;
};

struct Event {
  yaml_event_t event;
  bool valid = false;
  ~Event() {
    if (valid) yaml_event_delete(&event);
  }
};

}  // namespace

void CheckDocumentLimits(const std::string& text, const std::string& source,
                         const DocumentLimits& limits) {
  Parser parser;
  yaml_parser_set_input_string(&parser.parser, reinterpret_cast<const unsigned char*>(text.data()),
                               text.size());
  // The collections open around the next event.
  struct Frame {
    bool is_map = false;
    bool key_next = true;     // a mapping's next node is a key
    bool counted = false;     // this is list_key's value: its entries are counted
    std::string last_key;     // a mapping's key of the value that comes next
  };
  std::vector<Frame> open;
  long entries = 0, nodes = 0;
  for (;;) {
    Event event;
    if (!yaml_parser_parse(&parser.parser, &event.event)) return;  // the full parser says why
    event.valid = true;
    const yaml_event_type_t type = event.event.type;
    if (type == YAML_STREAM_END_EVENT) return;
    if (type == YAML_MAPPING_END_EVENT || type == YAML_SEQUENCE_END_EVENT) {
      if (!open.empty()) open.pop_back();
      continue;
    }
    const bool opens = type == YAML_MAPPING_START_EVENT || type == YAML_SEQUENCE_START_EVENT;
    if (!opens && type != YAML_SCALAR_EVENT && type != YAML_ALIAS_EVENT) continue;
    if (++nodes > limits.max_nodes) {
      throw InputError(Where(source, event.event.start_mark) + ": the document holds more than " +
                       std::to_string(limits.max_nodes) + " values; no scene is this large");
    }
    bool counted = false;
    if (!open.empty()) {
      Frame& parent = open.back();
      if (parent.is_map && parent.key_next) {
        parent.last_key = type == YAML_SCALAR_EVENT
                              ? reinterpret_cast<const char*>(event.event.data.scalar.value)
                              : "";
        parent.key_next = false;
        if (opens) {  // a complex key: its contents are nobody's entries
          Frame key;
          key.is_map = type == YAML_MAPPING_START_EVENT;
          open.push_back(key);
        }
        continue;
      }
      // A value: a list's item, or the value of a mapping's key.
      if (parent.counted && ++entries > limits.max_entries) {
        throw InputError(Where(source, event.event.start_mark) + ": " + limits.list_key +
                         ": lists more than " + std::to_string(limits.max_entries) + " " +
                         limits.entries_text);
      }
      counted = open.size() == 1 && parent.is_map && parent.last_key == limits.list_key;
      if (parent.is_map) parent.key_next = true;
    }
    if (opens) {
      Frame frame;
      frame.is_map = type == YAML_MAPPING_START_EVENT;
      frame.counted = counted;
      open.push_back(frame);
    }
  }
}

}  // namespace formation
