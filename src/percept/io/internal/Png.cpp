#include "percept/io/internal/Png.hpp"

#include "percept/core/Error.hpp"

#include <png.h>
#include <zlib.h>

#include <csetjmp>
#include <cstdio>
#include <vector>

namespace percept::io::internal {

namespace {

struct File {
    std::FILE* f = nullptr;
    ~File() {
        if (f) std::fclose(f);
    }
};

}  // namespace

void WriteGrayPng(const std::filesystem::path& file, const void* data, int width, int height,
                  int bits) {
    PERCEPT_ENSURE(bits == 8 || bits == 16, "PNG bit depth must be 8 or 16, got {}", bits);
    File out;
    out.f = std::fopen(file.c_str(), "wb");
    if (!out.f) PERCEPT_THROW("{}: cannot write the image (check the folder)", file.string());
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info) {
        png_destroy_write_struct(&png, &info);
        PERCEPT_THROW("{}: cannot start the PNG encoder", file.string());
    }
    // libpng reports errors by longjmp; no C++ object with a destructor lives across it here.
    std::vector<png_bytep> rows(static_cast<std::size_t>(height));
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        PERCEPT_THROW("{}: PNG encoding failed (disk full?)", file.string());
    }
    png_init_io(png, out.f);
    png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), bits,
                 PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
    png_set_compression_level(png, 1);
    png_set_compression_strategy(png, bits == 16 ? Z_RLE : Z_DEFAULT_STRATEGY);
    png_write_info(png, info);
    if (bits == 16) png_set_swap(png);  // PNG stores 16-bit samples big-endian
    const std::size_t row_bytes = static_cast<std::size_t>(width) * (bits / 8);
    for (int y = 0; y < height; ++y) {
        rows[y] = const_cast<png_bytep>(static_cast<const png_byte*>(data) + y * row_bytes);
    }
    png_write_image(png, rows.data());
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    if (std::fflush(out.f) != 0) PERCEPT_THROW("{}: cannot write the image", file.string());
}

}  // namespace percept::io::internal
