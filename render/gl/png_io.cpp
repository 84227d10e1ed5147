#include "render/gl/png_io.hpp"

#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <ostream>
#include <vector>

#include "engine/types.hpp"
#include "process/files.hpp"

namespace marsadcs {

namespace {

// libpng reports errors by longjmp; only trivially destructible locals live in the jumping frames.
struct PngError {
  std::jmp_buf jump;
  char message[256] = {};
};

void on_png_error(png_structp png, png_const_charp msg) {
  auto* err = static_cast<PngError*>(png_get_error_ptr(png));
  std::snprintf(err->message, sizeof err->message, "%s", msg ? msg : "libpng error");
  std::longjmp(err->jump, 1);
}

void on_png_warning(png_structp, png_const_charp) {}  // warnings (e.g. odd chunks) are harmless

// Writer: bytes go straight into the atomic-write stream.
void write_to_stream(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::ostream*>(png_get_io_ptr(png));
  out->write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(length));
}

void flush_stream(png_structp png) { static_cast<std::ostream*>(png_get_io_ptr(png))->flush(); }

// Returns false with err->message set when libpng fails.
bool encode(std::ostream& out, const Image& img, const std::vector<png_bytep>& rows, PngError* err) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, err, on_png_error, on_png_warning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (setjmp(err->jump)) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  if (!info) png_error(png, "out of memory");
  png_set_write_fn(png, &out, write_to_stream, flush_stream);
  // Speed over size: zlib level 1 and the SUB filter on every row.
  png_set_compression_level(png, 1);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_IHDR(png, info, static_cast<png_uint_32>(img.width), static_cast<png_uint_32>(img.height),
               8, PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_BASE,
               PNG_FILTER_TYPE_BASE);
  png_write_info(png, info);
  png_write_image(png, const_cast<png_bytepp>(rows.data()));
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

// Reader: bytes come from the whole file in memory; running past its end means truncation.
struct MemoryReader {
  const std::string* bytes;
  std::size_t pos;
};

void read_from_memory(png_structp png, png_bytep data, png_size_t length) {
  auto* in = static_cast<MemoryReader*>(png_get_io_ptr(png));
  if (length > in->bytes->size() - in->pos) png_error(png, "unexpected end of file");
  std::memcpy(data, in->bytes->data() + in->pos, length);
  in->pos += length;
}

// libpng state of one read, destroyed by the owner (read_png) whatever happens.
struct ReadState {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~ReadState() {
    if (png) png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
  }
};

// Reads the header and sets up the RGBA8 transforms; false with err->message on failure.
bool read_header(ReadState& st, MemoryReader* in, PngError* err) {
  st.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, err, on_png_error, on_png_warning);
  if (!st.png) return false;
  st.info = png_create_info_struct(st.png);
  if (setjmp(err->jump)) return false;
  if (!st.info) png_error(st.png, "out of memory");
  png_set_read_fn(st.png, in, read_from_memory);
  // Refuse absurd sizes before allocating (kMaxPngSide: frames and textures stay within it).
  png_set_user_limits(st.png, kMaxPngSide, kMaxPngSide);
  png_read_info(st.png, st.info);
  // Any colour type and depth to 8-bit RGBA.
  png_set_expand(st.png);
  png_set_strip_16(st.png);
  png_set_gray_to_rgb(st.png);
  png_set_add_alpha(st.png, 0xFF, PNG_FILLER_AFTER);
  png_set_interlace_handling(st.png);
  png_read_update_info(st.png, st.info);
  if (png_get_rowbytes(st.png, st.info) != static_cast<png_size_t>(png_get_image_width(st.png, st.info)) * 4)
    png_error(st.png, "unsupported pixel layout");
  return true;
}

// Decodes every row into the buffers rows points at (allocated by the caller, so no C++ object
// lives in this frame that libpng may jump out of).
bool read_pixels(ReadState& st, png_bytepp rows, PngError* err) {
  if (setjmp(err->jump)) return false;
  png_read_image(st.png, rows);
  png_read_end(st.png, nullptr);
  return true;
}

}  // namespace

void write_png(const std::string& path, const Image& img) {
  // Refuse malformed images before touching the disk.
  if (img.width <= 0 || img.height <= 0 ||
      img.rgba.size() != static_cast<std::size_t>(img.width) * img.height * 4)
    throw InputError(path + ": cannot write a " + std::to_string(img.width) + "x" +
                     std::to_string(img.height) + " image holding " +
                     std::to_string(img.rgba.size()) + " bytes");
  std::vector<png_bytep> rows(static_cast<std::size_t>(img.height));
  for (int y = 0; y < img.height; ++y) rows[y] = const_cast<png_bytep>(img.pixel(0, y));
  write_atomically(path, [&](std::ostream& out) {
    PngError err;
    if (!encode(out, img, rows, &err))
      throw InputError(path + ": PNG encoding failed (" + err.message + ")");
  });
}

Image read_png(const std::string& path) {
  const std::string bytes = read_file(path, "PNG", kMaxPngBytes);
  // The 8-byte signature tells a PNG from anything else.
  if (bytes.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) != 0)
    throw InputError(path + ": not a PNG file");
  // The IHDR chunk follows the signature: width and height big-endian at bytes 16 and 20. Said
  // here in words; libpng's own limit (set in read_header) only backs this up.
  if (bytes.size() >= 24 && bytes.compare(12, 4, "IHDR") == 0) {
    auto be32 = [&](std::size_t at) {
      std::uint32_t v = 0;
      for (std::size_t i = 0; i < 4; ++i) v = v << 8 | static_cast<unsigned char>(bytes[at + i]);
      return v;
    };
    const std::uint32_t w = be32(16), h = be32(20);
    if (w > kMaxPngSide || h > kMaxPngSide)
      throw InputError(path + ": the image is " + std::to_string(w) + "x" + std::to_string(h) +
                       " pixels, more than the " + std::to_string(kMaxPngSide) + "x" +
                       std::to_string(kMaxPngSide) + " allowed; scale it down");
  }
  MemoryReader in{&bytes, 0};
  ReadState st;
  PngError err;
  auto fail = [&] { return InputError(path + ": truncated or corrupt PNG (" + err.message + ")"); };
  if (!read_header(st, &in, &err)) throw fail();
  Image img;
  img.width = static_cast<int>(png_get_image_width(st.png, st.info));
  img.height = static_cast<int>(png_get_image_height(st.png, st.info));
  img.rgba.resize(static_cast<std::size_t>(img.width) * img.height * 4);
  std::vector<png_bytep> rows(static_cast<std::size_t>(img.height));
  for (int y = 0; y < img.height; ++y) rows[y] = img.pixel(0, y);
  if (!read_pixels(st, rows.data(), &err)) throw fail();
  return img;
}

// ---- PngWriteQueue ----

PngWriteQueue::PngWriteQueue(std::size_t max_pending)
    : max_pending_(max_pending == 0 ? 1 : max_pending), worker_([this] { work(); }) {}

void PngWriteQueue::rethrow_locked() {
  if (error_) std::rethrow_exception(error_);
}

void PngWriteQueue::push(std::string path, Image img) {
  std::unique_lock lock(mutex_);
  // Block while the queue is full; wake early on a worker error.
  changed_.wait(lock, [&] { return error_ || pending_.size() < max_pending_; });
  rethrow_locked();
  pending_.emplace_back(std::move(path), std::move(img));
  changed_.notify_all();
}

void PngWriteQueue::finish() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return error_ || (pending_.empty() && !busy_); });
  rethrow_locked();
}

PngWriteQueue::~PngWriteQueue() {
  try {
    finish();
  } catch (...) {
  }
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  worker_.join();
}

void PngWriteQueue::work() {
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return stop_ || !pending_.empty(); });
    if (pending_.empty()) return;  // stop_ with nothing left
    auto job = std::move(pending_.front());
    pending_.pop_front();
    changed_.notify_all();  // a slot is free: a blocked push() may go on
    // After an error, drop the rest: the caller is told once and nothing more is written.
    if (error_) continue;
    busy_ = true;
    lock.unlock();
    std::exception_ptr failure;
    try {
      write_png(job.first, job.second);
    } catch (...) {
      failure = std::current_exception();
    }
    lock.lock();
    busy_ = false;
    if (failure && !error_) error_ = failure;
    changed_.notify_all();
  }
}

}  // namespace marsadcs
