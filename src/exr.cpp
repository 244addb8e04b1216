#include "penumbra/exr.h"

#include "penumbra/error.h"

#ifdef PENUMBRA_HAVE_OPENEXR
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIO.h>
#include <ImfOutputFile.h>
#include <ImathBox.h>
#include <Iex.h>

#include <cstring>
#endif

namespace penumbra {

#ifdef PENUMBRA_HAVE_OPENEXR
namespace {

// OpenEXR streams over a std::string, in memory.
class String_ostream : public Imf::OStream {
 public:
  explicit String_ostream(std::string& out) : Imf::OStream("memory"), out_(out) {}
  void write(const char c[], int n) override {
    if (pos_ + n > out_.size()) out_.resize(pos_ + n);
    std::memcpy(&out_[pos_], c, n);
    pos_ += n;
  }
  uint64_t tellp() override { return pos_; }
  void seekp(uint64_t pos) override { pos_ = pos; }

 private:
  std::string& out_;
  std::size_t pos_ = 0;
};

class String_istream : public Imf::IStream {
 public:
  explicit String_istream(const std::string& in) : Imf::IStream("memory"), in_(in) {}
  bool read(char c[], int n) override {
    if (pos_ + n > in_.size()) throw Iex::InputExc("unexpected end of the EXR data");
    std::memcpy(c, in_.data() + pos_, n);
    pos_ += n;
    return pos_ < in_.size();
  }
  uint64_t tellg() override { return pos_; }
  void seekg(uint64_t pos) override { pos_ = pos; }

 private:
  const std::string& in_;
  std::size_t pos_ = 0;
};

}  // namespace

bool exr_supported() { return true; }

std::string encode_exr(int width, int height, const std::vector<Exr_channel>& channels) {
  const std::size_t n = static_cast<std::size_t>(width) * height;
  if (width <= 0 || height <= 0 || channels.empty()) throw Error(Error_kind::internal, "encode_exr: empty image");
  for (const Exr_channel& c : channels)
    if (c.values.size() != n) throw Error(Error_kind::internal, "encode_exr: channel '" + c.name + "' has the wrong size");
  std::string out;
  try {
    Imf::Header header(width, height);
    header.compression() = Imf::ZIP_COMPRESSION;
    for (const Exr_channel& c : channels) header.channels().insert(c.name, Imf::Channel(Imf::FLOAT));
    Imf::FrameBuffer fb;
    for (const Exr_channel& c : channels)
      fb.insert(c.name, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(const_cast<float*>(c.values.data())),
                                   sizeof(float), sizeof(float) * static_cast<std::size_t>(width)));
    String_ostream os(out);
    Imf::OutputFile file(os, header);
    file.setFrameBuffer(fb);
    file.writePixels(height);
  } catch (const std::exception& e) {
    throw Error(Error_kind::internal, std::string("OpenEXR: ") + e.what());
  }
  return out;
}

void decode_exr(const std::string& bytes, int& width, int& height, std::vector<Exr_channel>& channels) {
  try {
    String_istream is(bytes);
    Imf::InputFile file(is);
    const Imath::Box2i dw = file.header().dataWindow();
    width = dw.max.x - dw.min.x + 1;
    height = dw.max.y - dw.min.y + 1;
    channels.clear();
    for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it)
      channels.push_back({it.name(), std::vector<float>(static_cast<std::size_t>(width) * height)});
    Imf::FrameBuffer fb;
    for (Exr_channel& c : channels)
      fb.insert(c.name, Imf::Slice(Imf::FLOAT,
                                   reinterpret_cast<char*>(c.values.data()) -
                                       (static_cast<std::ptrdiff_t>(dw.min.x) + static_cast<std::ptrdiff_t>(dw.min.y) * width) *
                                           static_cast<std::ptrdiff_t>(sizeof(float)),
                                   sizeof(float), sizeof(float) * static_cast<std::size_t>(width)));
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
  } catch (const std::exception& e) {
    throw Error(Error_kind::bad_input, std::string("OpenEXR: cannot decode: ") + e.what());
  }
}

#else

bool exr_supported() { return false; }

std::string encode_exr(int, int, const std::vector<Exr_channel>&) {
  throw Error(Error_kind::not_supported, "this penumbra was built without OpenEXR (install libopenexr-dev and rebuild)");
}

void decode_exr(const std::string&, int&, int&, std::vector<Exr_channel>&) {
  throw Error(Error_kind::not_supported, "this penumbra was built without OpenEXR (install libopenexr-dev and rebuild)");
}

#endif

}  // namespace penumbra
