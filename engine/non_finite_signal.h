// A signal that is no longer a number (NaN) or infinite must not reach a CSV as if it were a
// result: the recorder checks every value it is about to write, and the run fails at that
// instant (exit 1, the rows before it kept), naming the block and port where the value first
// appears, found by walking upstream from the Scope while the inputs are non-finite too.
#pragma once

#include <string>

namespace wiresim {

class Evaluator;

// The message for a non-finite value at input `port` of recording block `block`:
// "block 'f' (Fcn): output 'out' is NaN (it reaches 'scope.y' through 'g')".
std::string DescribeNonFiniteInput(const Evaluator& ev, int block, int port);

}  // namespace wiresim
