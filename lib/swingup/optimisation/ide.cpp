#include "swingup/optimisation/ide.hpp"

namespace swingup {

const char* to_string(Mutation m) {
  switch (m) {
    case Mutation::Rand1: return "rand1";
    case Mutation::Best1: return "best1";
    case Mutation::CurrentToBest1: return "current-to-best1";
  }
  return "?";
}

bool parse_mutation(const std::string& s, Mutation& out) {
  for (Mutation m : {Mutation::Rand1, Mutation::Best1, Mutation::CurrentToBest1})
    if (s == to_string(m)) {
      out = m;
      return true;
    }
  return false;
}

}  // namespace swingup
