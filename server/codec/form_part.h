// One part of a multipart/form-data body (RFC 7578): a file or a plain field. The HTTP
// layer splits a request into these (server/http/multipart.h); the map-form codec
// (map_form.h) and `hevcal import` read them.
//
// Value type; thread-compatible.
#ifndef HEVCAL_SERVER_CODEC_FORM_PART_H_
#define HEVCAL_SERVER_CODEC_FORM_PART_H_

#include <string>

namespace hevcal::codec {

struct FormPart {
  std::string name;          // the form field name
  std::string filename;      // empty for plain fields
  std::string content_type;  // empty when the part names none
  std::string body;
  bool is_file() const { return !filename.empty(); }
};

}  // namespace hevcal::codec

#endif  // HEVCAL_SERVER_CODEC_FORM_PART_H_
