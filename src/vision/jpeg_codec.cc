#include "vision/jpeg_codec.h"

#include <csetjmp>
#include <cstddef>
#include <cstdio>  // jpeglib.h needs FILE and size_t first
#include <string>

#include <jpeglib.h>

#include "formsim/error.h"

namespace formsim::vision {

namespace {

// libjpeg's default error handler calls exit(): this one jumps back to the call instead, and
// keeps warnings off stderr.
struct ErrorJump {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void error_exit(j_common_ptr cinfo) {
  auto* e = reinterpret_cast<ErrorJump*>(cinfo->err);
  e->mgr.format_message(cinfo, e->message);
  std::longjmp(e->jump, 1);
}
void output_nothing(j_common_ptr) {}

void init_error(ErrorJump& e, jpeg_compress_struct* c, jpeg_decompress_struct* d) {
  jpeg_std_error(&e.mgr);
  e.mgr.error_exit = error_exit;
  e.mgr.output_message = output_nothing;
  e.message[0] = '\0';
  if (c) c->err = &e.mgr;
  if (d) d->err = &e.mgr;
}

// A destination that grows a std::vector: the first guess holds any frame at quality <= 100
// with room to spare, so it rarely grows.
struct VectorDestination {
  jpeg_destination_mgr mgr;
  std::vector<std::uint8_t>* out;
};

void dest_init(j_compress_ptr cinfo) {
  auto* d = reinterpret_cast<VectorDestination*>(cinfo->dest);
  const std::size_t guess =
      static_cast<std::size_t>(cinfo->image_width) * cinfo->image_height * 3 / 2 + 1024;
  if (d->out->size() < guess) d->out->resize(guess);
  d->mgr.next_output_byte = d->out->data();
  d->mgr.free_in_buffer = d->out->size();
}

boolean dest_grow(j_compress_ptr cinfo) {
  auto* d = reinterpret_cast<VectorDestination*>(cinfo->dest);
  const std::size_t used = d->out->size();
  d->out->resize(used * 2);
  d->mgr.next_output_byte = d->out->data() + used;
  d->mgr.free_in_buffer = d->out->size() - used;
  return TRUE;
}

void dest_term(j_compress_ptr cinfo) {
  auto* d = reinterpret_cast<VectorDestination*>(cinfo->dest);
  d->out->resize(d->out->size() - d->mgr.free_in_buffer);
}

// Both halves in one frame without objects that have destructors, so that the longjmp of an
// error skips none; returns the error text, or empty.
void round_trip(std::uint8_t* rgba, int width_px, int height_px, int quality,
                std::vector<std::uint8_t>* jpeg, char* error) {
  jpeg_compress_struct c{};
  jpeg_decompress_struct d{};
  ErrorJump e{};
  init_error(e, &c, &d);
  VectorDestination dest{};
  dest.out = jpeg;
  volatile bool made_c = false, made_d = false;  // read after a longjmp
  if (setjmp(e.jump)) {
    if (made_c) jpeg_destroy_compress(&c);
    if (made_d) jpeg_destroy_decompress(&d);
    std::snprintf(error, JMSG_LENGTH_MAX, "%s", e.message[0] ? e.message : "libjpeg failed");
    return;
  }
  jpeg_create_compress(&c);
  made_c = true;
  dest.mgr.init_destination = dest_init;
  dest.mgr.empty_output_buffer = dest_grow;
  dest.mgr.term_destination = dest_term;
  c.dest = &dest.mgr;
  c.image_width = static_cast<JDIMENSION>(width_px);
  c.image_height = static_cast<JDIMENSION>(height_px);
  c.input_components = 4;
  c.in_color_space = JCS_EXT_RGBX;  // the alpha byte is skipped
  jpeg_set_defaults(&c);
  jpeg_set_quality(&c, quality, TRUE);  // TRUE: baseline-compatible tables, as imencode
  jpeg_start_compress(&c, TRUE);
  const std::size_t row = static_cast<std::size_t>(width_px) * 4;
  while (c.next_scanline < c.image_height) {
    JSAMPROW r = rgba + row * c.next_scanline;
    jpeg_write_scanlines(&c, &r, 1);
  }
  jpeg_finish_compress(&c);
  jpeg_destroy_compress(&c);
  made_c = false;

  jpeg_create_decompress(&d);
  made_d = true;
  jpeg_mem_src(&d, jpeg->data(), static_cast<unsigned long>(jpeg->size()));
  jpeg_read_header(&d, TRUE);
  d.out_color_space = JCS_EXT_RGBA;  // alpha 255
  jpeg_start_decompress(&d);
  if (d.output_width != c.image_width || d.output_height != c.image_height ||
      d.output_components != 4) {
    std::snprintf(error, JMSG_LENGTH_MAX, "%s", "the decoded frame has another size");
  } else {
    while (d.output_scanline < d.output_height) {
      JSAMPROW r = rgba + row * d.output_scanline;
      jpeg_read_scanlines(&d, &r, 1);
    }
    jpeg_finish_decompress(&d);
  }
  jpeg_destroy_decompress(&d);
}

}  // namespace

JpegQuantTables jpeg_quant_tables(int quality) {
  if (quality < 1 || quality > 100) throw Error("vision: JPEG needs a quality in [1, 100]");
  jpeg_compress_struct c{};
  ErrorJump e{};
  init_error(e, &c, nullptr);
  JpegQuantTables tables{};
  if (setjmp(e.jump)) {
    jpeg_destroy_compress(&c);
    throw Error(std::string("vision: JPEG: ") + (e.message[0] ? e.message : "libjpeg failed"));
  }
  jpeg_create_compress(&c);
  c.in_color_space = JCS_RGB;
  c.input_components = 3;
  jpeg_set_defaults(&c);
  jpeg_set_quality(&c, quality, TRUE);
  for (std::size_t t = 0; t < 2; ++t)
    for (std::size_t i = 0; i < 64; ++i) tables[t][i] = c.quant_tbl_ptrs[t]->quantval[i];
  jpeg_destroy_compress(&c);
  return tables;
}

void JpegRoundTrip::apply(std::uint8_t* rgba, int width_px, int height_px, int quality) {
  if (width_px <= 0 || height_px <= 0 || quality < 1 || quality > 100)
    throw Error("vision: JPEG needs a non-empty frame and a quality in [1, 100]");
  char error[JMSG_LENGTH_MAX] = {};
  round_trip(rgba, width_px, height_px, quality, &jpeg_, error);
  if (error[0]) throw Error(std::string("vision: JPEG: ") + error);
}

}  // namespace formsim::vision
