#include "image/gif_io.h"

#include <gif_lib.h>

#include <algorithm>
#include <cstring>
#include <string>

#include "core/atomic_file.h"

namespace st {
namespace {

int AppendBytes(GifFileType* gif, const GifByteType* data, int n) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(gif->UserData);
  out->insert(out->end(), data, data + n);
  return n;
}

Status GifError(const char* step, int code) {
  const char* what = GifErrorString(code);
  return ProcessingError(std::string("GIF encoding failed at ") + step + ": " +
                         (what ? what : "unknown giflib error"));
}

// Red, green and blue planes of every frame stacked vertically, for one global quantization.
void SplitPlanes(const std::vector<Image8>& frames, std::vector<GifByteType>* r,
                 std::vector<GifByteType>* g, std::vector<GifByteType>* b) {
  const size_t per = size_t(frames[0].width) * frames[0].height;
  r->resize(per * frames.size());
  g->resize(r->size());
  b->resize(r->size());
  for (size_t f = 0; f < frames.size(); ++f) {
    const Image8& im = frames[f];
    const int c = im.channels;
    for (size_t i = 0; i < per; ++i) {
      const std::uint8_t* p = &im.pixels[i * c];
      (*r)[f * per + i] = p[0];
      (*g)[f * per + i] = c >= 3 ? p[1] : p[0];
      (*b)[f * per + i] = c >= 3 ? p[2] : p[0];
    }
  }
}

Status PutLoopExtension(GifFileType* gif, int loop_count) {
  static const GifByteType kNetscape[] = "NETSCAPE2.0";
  const GifByteType loop[3] = {1, GifByteType(loop_count & 0xff), GifByteType((loop_count >> 8) & 0xff)};
  if (EGifPutExtensionLeader(gif, APPLICATION_EXT_FUNC_CODE) == GIF_ERROR ||
      EGifPutExtensionBlock(gif, 11, kNetscape) == GIF_ERROR ||
      EGifPutExtensionBlock(gif, 3, loop) == GIF_ERROR || EGifPutExtensionTrailer(gif) == GIF_ERROR) {
    return GifError("the loop extension", gif->Error);
  }
  return Status::Ok();
}

Status PutFrame(GifFileType* gif, const GifByteType* indices, int w, int h, int delay_cs) {
  // Graphics Control Extension: disposal "do not dispose" (1 << 2), no transparency.
  const GifByteType gce[4] = {0x04, GifByteType(delay_cs & 0xff), GifByteType((delay_cs >> 8) & 0xff), 0};
  if (EGifPutExtension(gif, GRAPHICS_EXT_FUNC_CODE, 4, gce) == GIF_ERROR) {
    return GifError("a frame's control extension", gif->Error);
  }
  if (EGifPutImageDesc(gif, 0, 0, w, h, false, nullptr) == GIF_ERROR) {
    return GifError("a frame's image descriptor", gif->Error);
  }
  for (int y = 0; y < h; ++y) {
    if (EGifPutLine(gif, const_cast<GifByteType*>(indices + size_t(y) * w), w) == GIF_ERROR) {
      return GifError("a frame's pixels", gif->Error);
    }
  }
  return Status::Ok();
}

// Exact palette when all frames together use at most 256 colours (a toon render usually does):
// colours sorted by value, so the palette does not depend on pixel order. False otherwise.
bool ExactPalette(const std::vector<GifByteType>& r, const std::vector<GifByteType>& g,
                  const std::vector<GifByteType>& b, std::vector<GifColorType>* palette,
                  std::vector<GifByteType>* indices) {
  auto key = [&](size_t i) { return (std::uint32_t(r[i]) << 16) | (std::uint32_t(g[i]) << 8) | b[i]; };
  std::vector<std::uint32_t> colours;
  std::vector<char> seen(1u << 24, 0);
  for (size_t i = 0; i < r.size(); ++i) {
    const std::uint32_t k = key(i);
    if (seen[k]) continue;
    seen[k] = 1;
    colours.push_back(k);
    if (colours.size() > 256) return false;
  }
  std::sort(colours.begin(), colours.end());
  std::vector<std::uint8_t> slot(1u << 24, 0);
  palette->assign(256, GifColorType{0, 0, 0});
  for (size_t c = 0; c < colours.size(); ++c) {
    slot[colours[c]] = std::uint8_t(c);
    (*palette)[c] = {GifByteType(colours[c] >> 16), GifByteType(colours[c] >> 8), GifByteType(colours[c])};
  }
  for (size_t i = 0; i < r.size(); ++i) (*indices)[i] = slot[key(i)];
  return true;
}

}  // namespace

Result<std::vector<std::uint8_t>> EncodeAnimatedGif(const std::vector<Image8>& frames,
                                                    const GifOptions& options) {
  if (frames.empty()) return ProcessingError("GIF encoding: no frames");
  const int w = frames[0].width, h = frames[0].height;
  for (const Image8& f : frames) {
    if (f.width != w || f.height != h || f.width <= 0 || f.height <= 0 || f.channels < 1 ||
        f.pixels.size() != size_t(f.width) * f.height * f.channels) {
      return ProcessingError("GIF encoding: frames must be non-empty and of one size");
    }
  }
  std::vector<GifByteType> r, g, b;
  SplitPlanes(frames, &r, &g, &b);
  const size_t per = size_t(w) * h;
  std::vector<GifByteType> indices(per * frames.size());
  int colors = 256;
  std::vector<GifColorType> palette(256);
  // More than 256 colours: giflib's median cut (5 bits per channel) over all frames at once.
  if (!ExactPalette(r, g, b, &palette, &indices) &&
      GifQuantizeBuffer(unsigned(w), unsigned(h * frames.size()), &colors, r.data(), g.data(),
                        b.data(), indices.data(), palette.data()) == GIF_ERROR) {
    return ProcessingError("GIF encoding: colour quantization failed");
  }
  std::vector<std::uint8_t> out;
  int error = 0;
  GifFileType* gif = EGifOpen(&out, AppendBytes, &error);
  if (gif == nullptr) return GifError("open", error);
  EGifSetGifVersion(gif, true);
  ColorMapObject* map = GifMakeMapObject(256, palette.data());
  Status st = Status::Ok();
  if (EGifPutScreenDesc(gif, w, h, 8, 0, map) == GIF_ERROR) st = GifError("the screen descriptor", gif->Error);
  if (st.ok()) st = PutLoopExtension(gif, options.loop_count);
  for (size_t f = 0; st.ok() && f < frames.size(); ++f) {
    st = PutFrame(gif, indices.data() + f * per, w, h, options.delay_cs);
  }
  GifFreeMapObject(map);
  if (EGifCloseFile(gif, &error) == GIF_ERROR && st.ok()) st = GifError("close", error);
  if (!st.ok()) return st;
  return out;
}

Status WriteAnimatedGif(const std::filesystem::path& path, const std::vector<Image8>& frames,
                        const GifOptions& options) {
  Result<std::vector<std::uint8_t>> bytes = EncodeAnimatedGif(frames, options);
  if (!bytes.ok()) return bytes.status();
  return WriteFileAtomic(path, *bytes);
}

namespace {

struct ReadCursor {
  const std::vector<std::uint8_t>* bytes;
  size_t pos = 0;
};

int ReadBytes(GifFileType* gif, GifByteType* dst, int n) {
  auto* cur = static_cast<ReadCursor*>(gif->UserData);
  const size_t take = std::min<size_t>(size_t(n), cur->bytes->size() - cur->pos);
  std::memcpy(dst, cur->bytes->data() + cur->pos, take);
  cur->pos += take;
  return int(take);
}

}  // namespace

Result<std::vector<Image8>> DecodeGifFrames(const std::vector<std::uint8_t>& bytes,
                                            const std::string& name) {
  ReadCursor cur{&bytes};
  int error = 0;
  GifFileType* gif = DGifOpen(&cur, ReadBytes, &error);
  if (gif == nullptr) return InvalidInput(name + ": not a GIF (" + GifErrorString(error) + ")");
  if (DGifSlurp(gif) == GIF_ERROR) {
    const std::string what = GifErrorString(gif->Error);
    DGifCloseFile(gif, &error);
    return InvalidInput(name + ": GIF could not be decoded (" + what + ")");
  }
  std::vector<Image8> frames;
  for (int i = 0; i < gif->ImageCount; ++i) {
    const SavedImage& s = gif->SavedImages[i];
    const ColorMapObject* map = s.ImageDesc.ColorMap ? s.ImageDesc.ColorMap : gif->SColorMap;
    if (map == nullptr) {
      DGifCloseFile(gif, &error);
      return InvalidInput(name + ": frame " + std::to_string(i) + " has no colour map");
    }
    Image8 im(s.ImageDesc.Width, s.ImageDesc.Height, 3);
    for (size_t p = 0; p < size_t(im.width) * im.height; ++p) {
      const int idx = std::min<int>(s.RasterBits[p], map->ColorCount - 1);
      im.pixels[p * 3 + 0] = map->Colors[idx].Red;
      im.pixels[p * 3 + 1] = map->Colors[idx].Green;
      im.pixels[p * 3 + 2] = map->Colors[idx].Blue;
    }
    frames.push_back(std::move(im));
  }
  DGifCloseFile(gif, &error);
  return frames;
}

}  // namespace st
