#include "percept/io/internal/Decode.hpp"

#include "percept/core/Error.hpp"

#include <png.h>
// jpeglib.h needs FILE and size_t declared first.
#include <cstdio>
#include <jpeglib.h>

#include <csetjmp>
#include <cstring>
#include <string>

namespace percept::io::internal {
namespace {

using SizeCheck = std::function<void(long long, long long)>;

// The decoders' C callbacks longjmp back here on errors. Only plain data lives in the frames
// between setjmp and longjmp (no destructors are skipped): the messages go to fixed buffers.
struct Failure {
    std::jmp_buf jump;
    char message[JMSG_LENGTH_MAX + 64] = {};
    bool warned = false;  // JPEG: a corrupt-data warning (the image would come back partly grey)
};

class File {
public:
    explicit File(const std::filesystem::path& path) : f_(std::fopen(path.c_str(), "rb")) {}
    ~File() {
        if (f_) std::fclose(f_);
    }
    File(const File&) = delete;
    File& operator=(const File&) = delete;
    FILE* get() const { return f_; }

private:
    FILE* f_;
};

enum class Kind { kOther, kPng, kJpeg };
Kind Sniff(FILE* f) {
    unsigned char b[8] = {};
    const std::size_t n = std::fread(b, 1, sizeof b, f);
    std::rewind(f);
    if (n == 8 && png_sig_cmp(b, 0, 8) == 0) return Kind::kPng;
    if (n >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) return Kind::kJpeg;
    return Kind::kOther;
}

// ---- PNG ----------------------------------------------------------------------------------

void PngError(png_structp png, png_const_charp msg) {
    auto* e = static_cast<Failure*>(png_get_error_ptr(png));
    std::snprintf(e->message, sizeof e->message, "%s", msg);
    std::longjmp(e->jump, 1);
}
void PngWarning(png_structp, png_const_charp) {}  // e.g. "iCCP: known incorrect sRGB profile"

struct PngInfo {
    png_uint_32 width = 0, height = 0;
    int channels = 0, depth = 0;  // after the transforms
};

// Sets up the transforms and reads the header; false with e.message set on failure.
bool PngHeader(png_structp png, png_infop info, FILE* f, Failure& e, PngInfo& out) {
    if (setjmp(e.jump)) return false;
    png_init_io(png, f);
    png_read_info(png, info);
    const int color = png_get_color_type(png, info), bits = png_get_bit_depth(png, info);
    if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
    if (color == PNG_COLOR_TYPE_GRAY && bits < 8) png_set_expand_gray_1_2_4_to_8(png);
    if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
    if (color == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(png);  // as OpenCV: BGRA
    if (bits == 16) png_set_swap(png);  // host order (little endian)
    png_set_bgr(png);
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    out.width = png_get_image_width(png, info);
    out.height = png_get_image_height(png, info);
    out.channels = png_get_channels(png, info);
    out.depth = png_get_bit_depth(png, info);
    return true;
}

bool PngRows(png_structp png, png_infop info, Failure& e, png_bytep* rows) {
    if (setjmp(e.jump)) return false;
    png_read_image(png, rows);
    png_read_end(png, info);
    return true;
}

// The size in a PNG's IHDR chunk (the first 24 bytes), read before libpng sees the file: a
// decompression bomb is refused from its header whatever the rest (its CRC included) holds.
void CheckPngHeaderSize(FILE* f, const SizeCheck& check_size) {
    unsigned char b[24];
    const bool ok = std::fread(b, 1, sizeof b, f) == sizeof b && std::memcmp(b + 12, "IHDR", 4) == 0;
    std::rewind(f);
    if (!ok) return;  // libpng says what is wrong
    auto be32 = [&](int at) {
        return (static_cast<long long>(b[at]) << 24) | (static_cast<long long>(b[at + 1]) << 16) |
               (static_cast<long long>(b[at + 2]) << 8) | b[at + 3];
    };
    check_size(be32(16), be32(20));
}

cv::Mat DecodePng(const std::filesystem::path& file, FILE* f, const SizeCheck& check_size) {
    CheckPngHeaderSize(f, check_size);
    Failure e;
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &e, PngError, PngWarning);
    if (!png) PERCEPT_THROW("{}: cannot start the PNG decoder", file.string());
    png_infop info = png_create_info_struct(png);
    struct Guard {
        png_structp* p;
        png_infop* i;
        ~Guard() { png_destroy_read_struct(p, i, nullptr); }
    } guard{&png, &info};
    if (!info) PERCEPT_THROW("{}: cannot start the PNG decoder", file.string());
    PngInfo h;
    if (!PngHeader(png, info, f, e, h)) PERCEPT_THROW("{}: cannot decode the image: not a readable PNG (libpng: {})", file.string(), e.message);
    if ((h.depth != 8 && h.depth != 16) || h.channels < 1 || h.channels > 4)
        PERCEPT_THROW("{}: a PNG of {} channels at {} bits is not read", file.string(), h.channels, h.depth);
    cv::Mat m(static_cast<int>(h.height), static_cast<int>(h.width), CV_MAKETYPE(h.depth == 16 ? CV_16U : CV_8U, h.channels));
    std::vector<png_bytep> rows(h.height);
    for (png_uint_32 y = 0; y < h.height; ++y) rows[y] = m.ptr(static_cast<int>(y));
    if (!PngRows(png, info, e, rows.data()))
        PERCEPT_THROW("{}: cannot decode the image: the PNG is corrupt or truncated (libpng: {})", file.string(),
                      e.message);
    return m;
}

// ---- JPEG ---------------------------------------------------------------------------------

void JpegError(j_common_ptr cinfo) {
    auto* e = static_cast<Failure*>(cinfo->client_data);
    (*cinfo->err->format_message)(cinfo, e->message);
    std::longjmp(e->jump, 1);
}
void JpegMessage(j_common_ptr cinfo, int level) {
    if (level >= 0) return;  // trace messages
    // A warning: corrupt data (libjpeg goes on, filling with grey). Keep the first.
    auto* e = static_cast<Failure*>(cinfo->client_data);
    if (!e->warned) (*cinfo->err->format_message)(cinfo, e->message);
    e->warned = true;
}

struct JpegInfo {
    JDIMENSION width = 0, height = 0;
    int channels = 0;
    bool supported = true;
};

bool JpegHeader(jpeg_decompress_struct& cinfo, FILE* f, Failure& e, JpegInfo& out) {
    if (setjmp(e.jump)) return false;
    jpeg_stdio_src(&cinfo, f);
    jpeg_read_header(&cinfo, TRUE);
    if (cinfo.jpeg_color_space == JCS_CMYK || cinfo.jpeg_color_space == JCS_YCCK) {
        out.supported = false;
        return true;
    }
    const bool gray = cinfo.jpeg_color_space == JCS_GRAYSCALE;
    cinfo.out_color_space = gray ? JCS_GRAYSCALE : JCS_EXT_BGR;
    jpeg_calc_output_dimensions(&cinfo);
    out.width = cinfo.output_width;
    out.height = cinfo.output_height;
    out.channels = cinfo.output_components;
    return true;
}

bool JpegRows(jpeg_decompress_struct& cinfo, Failure& e, cv::Mat& m) {
    if (setjmp(e.jump)) return false;
    jpeg_start_decompress(&cinfo);
    while (cinfo.output_scanline < cinfo.output_height) {
        JSAMPROW row = m.ptr(static_cast<int>(cinfo.output_scanline));
        jpeg_read_scanlines(&cinfo, &row, 1);
    }
    jpeg_finish_decompress(&cinfo);
    return true;
}

std::optional<cv::Mat> DecodeJpeg(const std::filesystem::path& file, FILE* f, const SizeCheck& check_size) {
    Failure e;
    jpeg_decompress_struct cinfo;
    jpeg_error_mgr jerr;
    cinfo.err = jpeg_std_error(&jerr);
    jerr.error_exit = JpegError;
    jerr.emit_message = JpegMessage;
    jpeg_create_decompress(&cinfo);
    cinfo.client_data = &e;
    struct Guard {
        jpeg_decompress_struct* c;
        ~Guard() { jpeg_destroy_decompress(c); }
    } guard{&cinfo};
    JpegInfo h;
    if (!JpegHeader(cinfo, f, e, h)) PERCEPT_THROW("{}: cannot decode the image: not a readable JPEG (libjpeg: {})", file.string(), e.message);
    if (!h.supported) return std::nullopt;  // CMYK: OpenCV converts it
    check_size(h.width, h.height);
    if (h.channels != 1 && h.channels != 3)
        PERCEPT_THROW("{}: a JPEG of {} channels is not read", file.string(), h.channels);
    cv::Mat m(static_cast<int>(h.height), static_cast<int>(h.width), CV_8UC(h.channels));
    if (!JpegRows(cinfo, e, m) || e.warned)
        PERCEPT_THROW("{}: cannot decode the image: the JPEG is corrupt or truncated (libjpeg: {})", file.string(),
                      e.message);
    return m;
}

}  // namespace

std::optional<cv::Mat> DecodePngOrJpeg(const std::filesystem::path& file, const SizeCheck& check_size) {
    const File f(file);
    if (!f.get()) PERCEPT_THROW("{}: cannot open the image: {}", file.string(), std::strerror(errno));
    switch (Sniff(f.get())) {
        case Kind::kPng: return DecodePng(file, f.get(), check_size);
        case Kind::kJpeg: return DecodeJpeg(file, f.get(), check_size);
        case Kind::kOther: break;
    }
    return std::nullopt;
}

}  // namespace percept::io::internal
