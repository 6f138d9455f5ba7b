#include "runtime/io/comedi_daq.hpp"

#include <comedilib.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace runtime::io {

namespace {

comedi_range to_comedi(const ComediRange& r) noexcept { return comedi_range{r.min, r.max, r.unit}; }

const char* unit_name(unsigned unit) noexcept {
  switch (unit) {
    case UNIT_volt: return "V";
    case UNIT_mA: return "mA";
    default: return "";
  }
}

std::string last_error() { return comedi_strerror(comedi_errno()); }

}  // namespace

Counts comedi_reading(std::uint32_t raw, const ComediRange& range, std::uint32_t maxdata) noexcept {
  comedi_range r = to_comedi(range);
  const Value v = from_physical(comedi_to_phys(raw, &r, maxdata));
  return {static_cast<std::int32_t>(raw), v.status};
}

Counts comedi_command(double value, const ComediRange& range, std::uint32_t maxdata) noexcept {
  if (!std::isfinite(value)) return {0, SampleStatus::kError};
  comedi_range r = to_comedi(range);
  const auto code = static_cast<std::int32_t>(comedi_from_phys(value, &r, maxdata));  // clamps to 0..maxdata
  return {code, value < range.min || value > range.max ? SampleStatus::kSaturated : SampleStatus::kOk};
}

ChannelDescriptor comedi_descriptor(const ComediRange& range, std::uint32_t maxdata) noexcept {
  int bits = 0;
  while (bits < 31 && (std::uint64_t{1} << bits) <= maxdata) ++bits;
  return {bits, range.min, range.max, unit_name(range.unit)};
}

ComediDaq::ComediDaq(const ComediOptions& options) : range_(options.range), aref_(options.aref) {
  const std::string& name = options.device;
  // NaN at either end of the range is what the saturated path relies on (also libcomedi's default).
  comedi_set_global_oor_behavior(COMEDI_OOR_NAN);
  dev_ = comedi_open(name.c_str());
  if (!dev_) throw std::runtime_error("comedi: cannot open device '" + name + "': " + last_error());
  try {
    auto setup = [&](int type, int wanted, const char* what, std::vector<ChannelDescriptor>& desc,
                     std::vector<std::uint32_t>& maxdata, std::vector<ComediRange>* ranges) {
      if (wanted == 0) return -1;
      const int subdevice = comedi_find_subdevice_by_type(dev_, type, 0);
      if (subdevice < 0) throw std::runtime_error("comedi: device '" + name + "' has no " + what + " subdevice");
      const int available = comedi_get_n_channels(dev_, static_cast<unsigned>(subdevice));
      if (available < 0) throw std::runtime_error("comedi: device '" + name + "': " + last_error());
      if (wanted > available)
        throw std::runtime_error("comedi: device '" + name + "' has " + std::to_string(available) + " " + what +
                                 " channels, " + std::to_string(wanted) + " requested");
      const int n = wanted < 0 ? available : wanted;
      for (int ch = 0; ch < n; ++ch) {
        const auto s = static_cast<unsigned>(subdevice), c = static_cast<unsigned>(ch);
        const lsampl_t top = comedi_get_maxdata(dev_, s, c);
        const comedi_range* r = comedi_get_range(dev_, s, c, range_);
        if (top == 0 || !r)
          throw std::runtime_error("comedi: device '" + name + "', " + what + " channel " + std::to_string(ch) +
                                   ": no range " + std::to_string(range_) + " (" + last_error() + ")");
        const ComediRange cr{r->min, r->max, r->unit};
        desc.push_back(comedi_descriptor(cr, top));
        maxdata.push_back(top);
        if (ranges) ranges->push_back(cr);
      }
      return subdevice;
    };
    subdevice_in_ = setup(COMEDI_SUBD_AI, options.n_in, "analog input", in_, maxdata_in_, &range_in_);
    subdevice_out_ = setup(COMEDI_SUBD_AO, options.n_out, "analog output", out_, maxdata_out_, nullptr);
  } catch (...) {
    comedi_close(dev_);
    throw;
  }
}

ComediDaq::~ComediDaq() {
  if (dev_) comedi_close(dev_);
}

bool ComediDaq::read(std::span<Counts> in) noexcept {
  if (in.size() != in_.size()) {
    error_ = "ComediDaq::read: span size differs from channels_in()";
    return false;
  }
  bool ok = true;
  for (std::size_t i = 0; i < in.size(); ++i) {
    lsampl_t raw = 0;
    if (comedi_data_read(dev_, static_cast<unsigned>(subdevice_in_), static_cast<unsigned>(i), range_, aref_, &raw) < 0) {
      in[i] = {0, SampleStatus::kError};
      ok = false;
      continue;
    }
    in[i] = comedi_reading(raw, range_in_[i], maxdata_in_[i]);
  }
  if (!ok) error_ = "ComediDaq::read: comedi_data_read failed";
  return ok;
}

bool ComediDaq::write(std::span<const Counts> out) noexcept {
  if (out.size() != out_.size()) {
    error_ = "ComediDaq::write: span size differs from channels_out()";
    return false;
  }
  bool ok = true;
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (out[i].status == SampleStatus::kError) {
      ok = false;
      error_ = "ComediDaq::write: a D/A sample is in error and was not sent";
      continue;
    }
    const auto code = static_cast<lsampl_t>(std::clamp<std::int64_t>(out[i].counts, 0, maxdata_out_[i]));
    if (comedi_data_write(dev_, static_cast<unsigned>(subdevice_out_), static_cast<unsigned>(i), range_, aref_, code) < 0) {
      ok = false;
      error_ = "ComediDaq::write: comedi_data_write failed";
    }
  }
  return ok;
}

}  // namespace runtime::io
