#pragma once
// What a URDF's text and numbers must be before anything reads them. liburdfdom drops what it
// cannot parse without a word (a <mass value="heavy"/> loses the link's mass), takes NaN, and
// hands the text to TinyXML 2.6.2, which reads past the end of a text that ends inside a UTF-8
// sequence. So the text is checked to be UTF-8 without NUL bytes, and every number the model
// takes is checked to be a finite number in a robot's range, each refusal naming the link or
// joint, the element, the attribute and the value.

#include <string>

class TiXmlDocument;

namespace formation {

/// Refuses (InputError naming `path` and the byte offset) a text that is not well-formed
/// UTF-8 or holds a NUL byte.
void CheckUrdfText(const std::string& path, const std::string& text);

/// Refuses (InputError naming `path`, the link or joint, the element, attribute and value) a
/// number of <mass>, <inertia>, <origin>, <cylinder>, <sphere>, <box>, <mesh scale>, <axis>
/// or <limit> that is not finite or not in a robot's range, and a robot name with control
/// characters.
void CheckUrdfNumbers(const std::string& path, const TiXmlDocument& document);

}  // namespace formation
