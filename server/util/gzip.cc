#include "server/util/gzip.h"

#include <zlib.h>

#include <limits>

namespace hevcal::util {
namespace {

constexpr int kGzipWindowBits = 15 + 16;  // a 32 KiB window, with the gzip header and trailer
constexpr int kMemLevel = 8;              // zlib's default

Bytef* InputBytes(std::string_view data) {
  // zlib's next_in is not const, but deflate and inflate only read it.
  return reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
}

std::string ZlibError(std::string_view what, int code, const z_stream& stream) {
  std::string message(what);
  message += ": ";
  message += stream.msg != nullptr ? stream.msg : zError(code);
  return message;
}

}  // namespace

Result<std::string> GzipCompress(std::string_view data) {
  if (data.size() > std::numeric_limits<uInt>::max()) {
    return Status::InvalidArgument("gzip: input of " + std::to_string(data.size()) + " bytes is too large");
  }
  z_stream stream{};
  int code = deflateInit2(&stream, Z_BEST_COMPRESSION, Z_DEFLATED, kGzipWindowBits, kMemLevel, Z_DEFAULT_STRATEGY);
  if (code != Z_OK) return Status::Internal(ZlibError("gzip: deflateInit2", code, stream));
  std::string out(deflateBound(&stream, static_cast<uLong>(data.size())), '\0');
  stream.next_in = InputBytes(data);
  stream.avail_in = static_cast<uInt>(data.size());
  stream.next_out = reinterpret_cast<Bytef*>(out.data());
  stream.avail_out = static_cast<uInt>(out.size());
  // deflateBound() leaves room for the whole output, so one Z_FINISH call completes it.
  code = deflate(&stream, Z_FINISH);
  const std::size_t written = stream.total_out;
  const std::string error = code == Z_STREAM_END ? std::string() : ZlibError("gzip: deflate", code, stream);
  deflateEnd(&stream);
  if (!error.empty()) return Status::Internal(error);
  out.resize(written);
  return out;
}

Result<std::string> GzipDecompress(std::string_view gzip, std::size_t max_bytes) {
  if (gzip.size() > std::numeric_limits<uInt>::max()) {
    return Status::InvalidArgument("gunzip: input of " + std::to_string(gzip.size()) + " bytes is too large");
  }
  z_stream stream{};
  int code = inflateInit2(&stream, kGzipWindowBits);
  if (code != Z_OK) return Status::Internal(ZlibError("gunzip: inflateInit2", code, stream));
  stream.next_in = InputBytes(gzip);
  stream.avail_in = static_cast<uInt>(gzip.size());
  std::string out;
  std::string chunk(64 * 1024, '\0');
  Status status = Status::Ok();
  while (true) {
    stream.next_out = reinterpret_cast<Bytef*>(chunk.data());
    stream.avail_out = static_cast<uInt>(chunk.size());
    code = inflate(&stream, Z_NO_FLUSH);
    out.append(chunk.data(), chunk.size() - stream.avail_out);
    if (out.size() > max_bytes) {
      status = Status::ResourceExhausted("gunzip: output larger than " + std::to_string(max_bytes) + " bytes");
      break;
    }
    if (code == Z_STREAM_END) {
      if (stream.avail_in == 0) break;
      // Another member follows (RFC 1952 allows several).
      code = inflateReset(&stream);
      if (code == Z_OK) continue;
    }
    if (code == Z_OK) continue;
    if (code == Z_BUF_ERROR && stream.avail_in == 0) {
      status = Status::InvalidArgument("gunzip: truncated input");
    } else {
      status = Status::InvalidArgument(ZlibError("gunzip: inflate", code, stream));
    }
    break;
  }
  inflateEnd(&stream);
  if (!status.ok()) return status;
  return out;
}

}  // namespace hevcal::util
