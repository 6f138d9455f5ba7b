#include "gendyn/kernels/kernel_set.hpp"

#include <stdexcept>

#include "gendyn/kernels/registry.hpp"

namespace gendyn::kernels {
namespace {

std::size_t slot(std::string_view name) {
  const std::vector<KernelSpec>& r = kernel_registry();
  for (std::size_t i = 0; i < r.size(); ++i)
    if (name == r[i].name) return i;
  throw std::logic_error("KernelSet: unknown kernel " + std::string(name));
}

}  // namespace

KernelSet::KernelSet() : kernels(kernel_registry().size()) {}

ir::Kernel& KernelSet::operator[](std::string_view name) { return kernels.at(slot(name)); }
const ir::Kernel& KernelSet::operator[](std::string_view name) const { return kernels.at(slot(name)); }

const ir::Kernel* KernelSet::find(std::string_view name) const {
  for (const ir::Kernel& k : kernels)
    if (!k.name.empty() && k.name == name) return &k;
  return nullptr;
}

std::vector<ir::Kernel*> KernelSet::all() {
  std::vector<ir::Kernel*> r;
  for (ir::Kernel& k : kernels)
    if (!k.name.empty()) r.push_back(&k);
  return r;
}

}  // namespace gendyn::kernels
