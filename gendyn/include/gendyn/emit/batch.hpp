#pragma once
// The batched kernels' fixed text (NAME_batch.hpp and NAME_batch.cpp; gendyn --batch): the
// layout's documentation and lane width, and the few functions the blocks call on vectors of
// states (load and store of a structure-of-arrays row, sin_cos, sqrt, atan2, select).
// The kernel bodies themselves are the single-state kernels' statements on those vectors
// (cpp_emitter.cpp's BodyEmitter with BodyOptions::batch).

#include <string>

#include "gendyn/emit/precision.hpp"

namespace gendyn::emit {

// The batch header's declarations before the kernels: the layout and kLanes.
std::string batch_header_source(const Precision& p);

// The batch source's functions on vectors (in an unnamed namespace), before the blocks;
// NAMESPACE stands for the kernels' namespace.
std::string batch_support_source(const Precision& p);

}  // namespace gendyn::emit
