#include "server/mdf4/mdf4_format.h"

#include <zlib.h>

#include <cstdio>
#include <limits>

namespace hevcal::mdf4::format {
namespace {

Bytef* InputBytes(std::string_view data) {
  // zlib's next_in is not const, but inflate and deflate only read it.
  return reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
}

// One inflate pass with `window_bits` (15 = zlib, -15 = raw deflate).
Result<std::string> InflateWith(std::string_view compressed, uint64_t expected_bytes, int window_bits) {
  z_stream stream{};
  if (inflateInit2(&stream, window_bits) != Z_OK) return Status::Internal("zlib: inflateInit2 failed");
  std::string out(static_cast<size_t>(expected_bytes), '\0');
  stream.next_in = InputBytes(compressed);
  stream.avail_in = static_cast<uInt>(compressed.size());
  stream.next_out = reinterpret_cast<Bytef*>(out.data());
  stream.avail_out = static_cast<uInt>(out.size());
  int code = inflate(&stream, Z_FINISH);
  // A stream that fills the buffer exactly but carries more output reports Z_BUF_ERROR.
  const uint64_t written = stream.total_out;
  std::string message = stream.msg != nullptr ? stream.msg : zError(code);
  inflateEnd(&stream);
  if (code != Z_STREAM_END) {
    if (code == Z_BUF_ERROR && written == expected_bytes) {
      return Status::InvalidArgument("inflates to more than the " + std::to_string(expected_bytes) +
                                     " bytes the block declares");
    }
    return Status::InvalidArgument("corrupt deflate data (" + message + ")");
  }
  if (written != expected_bytes) {
    return Status::InvalidArgument("inflates to " + std::to_string(written) + " bytes, the block declares " +
                                   std::to_string(expected_bytes));
  }
  return out;
}

}  // namespace

std::string Hex(uint64_t offset) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%llx", static_cast<unsigned long long>(offset));
  return buf;
}

Result<std::string> Inflate(std::string_view compressed, uint64_t expected_bytes) {
  if (compressed.size() > std::numeric_limits<uInt>::max() || expected_bytes > std::numeric_limits<uInt>::max()) {
    return Status::InvalidArgument("compressed block larger than 4 GiB");
  }
  auto zlib = InflateWith(compressed, expected_bytes, 15);
  if (zlib.ok()) return zlib;
  auto raw = InflateWith(compressed, expected_bytes, -15);
  if (raw.ok()) return raw;
  return zlib.status();
}

Result<std::string> Deflate(std::string_view data) {
  if (data.size() > std::numeric_limits<uLong>::max() / 2) return Status::InvalidArgument("block too large to compress");
  uLongf size = compressBound(static_cast<uLong>(data.size()));
  std::string out(size, '\0');
  const int code = compress2(reinterpret_cast<Bytef*>(out.data()), &size, InputBytes(data),
                             static_cast<uLong>(data.size()), Z_DEFAULT_COMPRESSION);
  if (code != Z_OK) return Status::Internal(std::string("zlib: compress2: ") + zError(code));
  out.resize(size);
  return out;
}

std::string Transpose(std::string_view data, uint32_t columns) {
  std::string out(data);
  if (columns < 2) return out;
  const size_t rows = data.size() / columns;
  for (size_t r = 0; r < rows; ++r) {
    for (size_t c = 0; c < columns; ++c) out[c * rows + r] = data[r * columns + c];
  }
  return out;
}

std::string Untranspose(std::string_view data, uint32_t columns) {
  std::string out(data);
  if (columns < 2) return out;
  const size_t rows = data.size() / columns;
  for (size_t r = 0; r < rows; ++r) {
    for (size_t c = 0; c < columns; ++c) out[r * columns + c] = data[c * rows + r];
  }
  return out;
}

}  // namespace hevcal::mdf4::format
