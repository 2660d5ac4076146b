// The JSON depth check: one pass over the text that tracks strings and the container stack only.
#include "agmap/io/limits.h"

#include <algorithm>
#include <vector>

#include "agmap/error.h"

namespace agmap {

namespace {

struct Level {
  bool object = false;
  bool expect_key = false;  // inside an object, before a key
  size_t index = 0;         // inside an array: the element being read
  std::string key;          // inside an object: the last key (at most 40 bytes kept)
};

// "meshes[0].extras[0][0]..." from the outermost levels, for the message.
std::string json_path(const std::vector<Level>& stack) {
  std::string out;
  const size_t shown = std::min<size_t>(stack.size(), 8);
  for (size_t i = 0; i < shown; ++i) {
    const Level& l = stack[i];
    if (l.object)
      out += (out.empty() ? "" : ".") + l.key;
    else
      out += "[" + std::to_string(l.index) + "]";
  }
  if (shown < stack.size()) out += "...";
  return out;
}

}  // namespace

void check_json_depth(const std::string& path, std::string_view text, const std::string& what) {
  std::vector<Level> stack;
  stack.reserve(kMaxJsonDepth + 1);
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    switch (c) {
      case '"': {
        const size_t start = ++i;
        while (i < text.size() && text[i] != '"') i += text[i] == '\\' ? 2 : 1;
        if (!stack.empty() && stack.back().object && stack.back().expect_key) {
          stack.back().key = std::string(
              text.substr(start, std::min<size_t>(std::min(i, text.size()) - start, 40)));
          stack.back().expect_key = false;
        }
        break;
      }
      case '{':
      case '[':
        if (static_cast<int>(stack.size()) >= kMaxJsonDepth)
          throw Error(path + ": " + what + " nests arrays and objects deeper than " +
                      std::to_string(kMaxJsonDepth) + " levels at '" + json_path(stack) + "'");
        stack.push_back(Level{c == '{', c == '{', 0, {}});
        break;
      case '}':
      case ']':
        if (!stack.empty()) stack.pop_back();
        break;
      case ',':
        if (!stack.empty()) {
          if (stack.back().object)
            stack.back().expect_key = true;
          else
            ++stack.back().index;
        }
        break;
      default:
        break;
    }
  }
}

}  // namespace agmap
