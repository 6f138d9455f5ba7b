#pragma once
// ComediDaq: a DaqBackend on a real card through libcomedi (target gendyn::runtime_comedi,
// built only when libcomedi is found). The first A/D (COMEDI_SUBD_AI) and D/A
// (COMEDI_SUBD_AO) subdevices are used, every channel on one range index; descriptors
// (bits from maxdata, min, max, unit) come from the device.
//
// Saturation: the library is put in COMEDI_OOR_NAN mode, where comedi_to_phys returns NaN for a
// reading at either end of the converter's range; from_physical turns that NaN into kSaturated.
// That conversion is comedi_reading() below, usable (and tested) without a device.
//
// Opening (constructor) throws std::runtime_error naming the device, e.g. when /dev/comedi0
// does not exist; read()/write() then only issue comedi_data_read/comedi_data_write, one
// channel at a time, and never allocate or throw.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "runtime/io/daq.hpp"

struct comedi_t_struct;  // libcomedi's comedi_t; comedilib.h is needed by the .cpp only

namespace runtime::io {

// A comedi_range by value, so this header does not need comedilib.h.
struct ComediRange {
  double min = -10, max = 10;
  unsigned unit = 0;  // UNIT_volt 0, UNIT_mA 1, UNIT_none 2
};

// A raw reading as read() reports it: the code, with the status comedi_to_phys (NaN mode)
// implies — kSaturated at 0 and maxdata.
Counts comedi_reading(std::uint32_t raw, const ComediRange& range, std::uint32_t maxdata) noexcept;

// A D/A value -> code through comedi_from_phys (clamped), kSaturated outside the range, kError
// if not finite: the libcomedi counterpart of to_counts.
Counts comedi_command(double value, const ComediRange& range, std::uint32_t maxdata) noexcept;

// The descriptor of a channel: bits from maxdata (4095 -> 12), range, unit name.
ChannelDescriptor comedi_descriptor(const ComediRange& range, std::uint32_t maxdata) noexcept;

struct ComediOptions {
  std::string device = "/dev/comedi0";
  int n_in = -1;       // A/D channels used, from channel 0; -1 = all of the subdevice's, 0 = none
  int n_out = -1;      // D/A channels, likewise
  unsigned range = 0;  // range index, every channel
  unsigned aref = 0;   // AREF_GROUND
};

class ComediDaq {
 public:
  explicit ComediDaq(const ComediOptions& options = {});  // throws std::runtime_error
  ~ComediDaq();
  ComediDaq(const ComediDaq&) = delete;
  ComediDaq& operator=(const ComediDaq&) = delete;

  std::span<const ChannelDescriptor> channels_in() const noexcept { return in_; }
  std::span<const ChannelDescriptor> channels_out() const noexcept { return out_; }
  const char* error() const noexcept { return error_; }
  bool read(std::span<Counts> in) noexcept;
  // kError samples are not sent (that channel keeps its last value) and make the call fail;
  // codes outside 0..maxdata are clamped.
  bool write(std::span<const Counts> out) noexcept;

 private:
  comedi_t_struct* dev_ = nullptr;
  int subdevice_in_ = -1, subdevice_out_ = -1;
  unsigned range_ = 0, aref_ = 0;
  std::vector<ChannelDescriptor> in_, out_;
  std::vector<ComediRange> range_in_;
  std::vector<std::uint32_t> maxdata_in_, maxdata_out_;
  const char* error_ = "";
};

}  // namespace runtime::io
