#include "tissueq/apps/png.hpp"

#include <png.h>
#include <zlib.h>

#include <csetjmp>
#include <cstdio>
#include <exception>

namespace tissueq::apps {

namespace {

struct Sink {
  std::vector<std::uint8_t>* out;
  char message[160];
};

void on_error(png_structp png, png_const_charp msg) {
  auto* s = static_cast<Sink*>(png_get_error_ptr(png));
  std::snprintf(s->message, sizeof s->message, "libpng: %s", msg != nullptr ? msg : "error");
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}

void on_write(png_structp png, png_bytep data, png_size_t n) {
  auto* s = static_cast<Sink*>(png_get_io_ptr(png));
  try {
    s->out->insert(s->out->end(), data, data + n);
  } catch (const std::exception&) {
    png_error(png, "out of memory");
  }
}

void on_flush(png_structp) {}

// The libpng calls, with no C++ object whose destructor a longjmp could skip.
bool write(png_structp png, png_infop info, const cv::Mat& img, int color_type) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_write_fn(png, png_get_error_ptr(png), on_write, on_flush);
  // cv::imencode(".png") without parameters: PngEncoder::write.
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_compression_level(png, Z_BEST_SPEED);
  png_set_compression_strategy(png, Z_RLE);
  png_set_IHDR(png, info, static_cast<png_uint_32>(img.cols), static_cast<png_uint_32>(img.rows), 8,
               color_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  png_write_info(png, info);
  if (img.channels() > 1) png_set_bgr(png);
  for (int y = 0; y < img.rows; ++y)
    png_write_row(png, const_cast<png_bytep>(img.ptr<std::uint8_t>(y)));
  png_write_end(png, info);
  return true;
}

}  // namespace

bool encode_png(const cv::Mat& img, std::vector<std::uint8_t>& out, std::string* error) noexcept {
  auto fail = [error](const char* why) {
    if (error != nullptr) {
      try {
        *error = why;
      } catch (...) {
      }
    }
    return false;
  };
  if (img.empty()) return fail("empty image");
  if (img.depth() != CV_8U) return fail("not 8 bits per channel");
  int color_type = 0;
  switch (img.channels()) {
    case 1:
      color_type = PNG_COLOR_TYPE_GRAY;
      break;
    case 3:
      color_type = PNG_COLOR_TYPE_RGB;
      break;
    case 4:
      color_type = PNG_COLOR_TYPE_RGB_ALPHA;
      break;
    default:
      return fail("not 1, 3 or 4 channels");
  }
  out.clear();
  Sink sink{&out, {}};
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, on_error, on_warning);
  if (png == nullptr) return fail("libpng: cannot create a writer");
  png_infop info = png_create_info_struct(png);
  const bool ok = info != nullptr && write(png, info, img, color_type);
  png_destroy_write_struct(&png, info != nullptr ? &info : nullptr);
  if (!ok) return fail(info == nullptr ? "libpng: out of memory" : sink.message);
  return true;
}

}  // namespace tissueq::apps
