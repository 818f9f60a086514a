// PNG output and input through libpng's simplified API (libpng >= 1.6).
#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "reeb/mesh/errors.h"
#include "reeb/render/render.h"

namespace reeb::render {

void write_png(const Image& image, const std::string& path) {
  if (image.width < 1 || image.height < 1 ||
      image.rgb.size() != 3 * static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height))
    throw InvalidInputError("write_png: " + path + ": image is " + std::to_string(image.width) + "x" +
                            std::to_string(image.height) + " with " + std::to_string(image.rgb.size()) +
                            " bytes (expected width*height*3)");
  FILE* fp = std::fopen(path.c_str(), "wb");
  if (!fp) throw InvalidInputError("write_png: cannot create " + path + ": " + std::strerror(errno));
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  const int ok = png_image_write_to_stdio(&png, fp, 0, image.rgb.data(), 0, nullptr);
  const std::string message = png.message;
  png_image_free(&png);
  const bool flushed = std::fflush(fp) == 0;
  const int saved_errno = errno;
  const bool closed = std::fclose(fp) == 0;
  if (!ok) throw InvalidInputError("write_png: cannot write " + path + ": " + message);
  if (!flushed || !closed)
    throw InvalidInputError("write_png: cannot write " + path + ": " + std::strerror(flushed ? errno : saved_errno));
}

Image read_png(const std::string& path) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) {
    const std::string message = png.message;
    png_image_free(&png);
    throw InvalidInputError("read_png: " + path + ": " + message);
  }
  png.format = PNG_FORMAT_RGB;
  Image img;
  img.width = static_cast<int>(png.width);
  img.height = static_cast<int>(png.height);
  img.rgb.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, img.rgb.data(), 0, nullptr)) {
    const std::string message = png.message;
    png_image_free(&png);
    throw InvalidInputError("read_png: " + path + ": " + message);
  }
  return img;
}

}  // namespace reeb::render
