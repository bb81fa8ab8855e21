// rho from images (SpinXForm's mapping, 8 and 16 bit, bottom-row origin) and from per-face text files.

#include "spin/io/rho_source.h"
#include "spin/mesh/primitives.h"
#include "test_util.h"

#include <cstring>
#include <fstream>
#include <limits>
#include <stb_image_write.h>
#include <zlib.h>

namespace spin {
namespace {

// A 4 x 2 image: bottom row white, top row black (written top row first, as image files store it).
std::string writeTwoRowPng(const std::string& dir) {
  const unsigned char pixels[8] = {0, 0, 0, 0, 255, 255, 255, 255};
  const std::string path = dir + "/rows.png";
  EXPECT_NE(stbi_write_png(path.c_str(), 4, 2, 1, pixels, 4), 0);
  return path;
}

TEST(RhoSource, ImageRowsCountFromTheBottom) {
  const std::string dir = test::tmpDir("rho_image");
  GrayImage img;
  ASSERT_TRUE(loadGrayImage(writeTwoRowPng(dir), img).ok());
  ASSERT_EQ(img.width, 4);
  ASSERT_EQ(img.height, 2);
  EXPECT_EQ(img.at(0, 0), 1.0); // bottom row
  EXPECT_EQ(img.at(0, 1), 0.0);
  // Bilinear between the rows, clamped outside.
  EXPECT_NEAR(img.sampleBilinear(1.0, 0.25), 0.75, 1e-15);
  EXPECT_EQ(img.sampleBilinear(-3.0, -3.0), 1.0);
  EXPECT_EQ(img.sampleBilinear(10.0, 10.0), 0.0);

  // On a UV sphere (v = 0 at the south pole) the southern faces get +scale, the northern ones -scale.
  TriMesh mesh;
  ASSERT_TRUE(buildTriMesh(uvSphere(16, 8), mesh).ok());
  Eigen::VectorXd rho;
  ASSERT_TRUE(rhoFromImage(mesh, img, 5.0, rho).ok());
  // Rows at pixel y = 0 (white) and y = 1 (black): a corner with texture coordinate v samples y = 2 v, so
  // its value is 1 - clamp(2 v, 0, 1); rho is (2 mean - 1) 5.
  for (int f = 0; f < mesh.nFaces(); ++f) {
    double mean = 0, vMin = 1, vMax = 0;
    for (int c = 0; c < 3; ++c) {
      const double v = mesh.cornerUV(f, 2 * c + 1);
      mean += (1.0 - std::min(1.0, std::max(0.0, 2.0 * v))) / 3;
      vMin = std::min(vMin, v);
      vMax = std::max(vMax, v);
    }
    EXPECT_NEAR(rho[f], (2 * mean - 1) * 5.0, 1e-12) << f;
    if (vMax <= 0.125) {
      EXPECT_GT(rho[f], 3.0) << f; // the south pole sits on the bottom (white) row
    }
    if (vMin >= 0.5) {
      EXPECT_EQ(rho[f], -5.0) << f; // the northern half is clamped to the top (black) row
    }
  }
}

// A minimal 16-bit grayscale PNG (zlib for the deflate stream and the CRCs).
void writePng16(const std::string& path, int w, int h, const std::vector<unsigned short>& topRowFirst) {
  auto be32 = [](std::string& s, uint32_t v) {
    for (int k = 3; k >= 0; --k) s.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
  };
  auto chunk = [&](std::string& png, const char* type, const std::string& data) {
    be32(png, static_cast<uint32_t>(data.size()));
    const std::string body = std::string(type, 4) + data;
    png += body;
    be32(png, static_cast<uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(body.data()), body.size())));
  };
  std::string png = "\x89PNG\r\n\x1a\n", ihdr, raw;
  be32(ihdr, w);
  be32(ihdr, h);
  ihdr += std::string("\x10\x00\x00\x00\x00", 5); // depth 16, gray, deflate, no filter, no interlace
  for (int y = 0; y < h; ++y) {
    raw.push_back(0); // filter: none
    for (int x = 0; x < w; ++x) {
      raw.push_back(static_cast<char>(topRowFirst[y * w + x] >> 8));
      raw.push_back(static_cast<char>(topRowFirst[y * w + x] & 0xff));
    }
  }
  uLongf size = compressBound(raw.size());
  std::string z(size, '\0');
  ASSERT_EQ(compress(reinterpret_cast<Bytef*>(&z[0]), &size, reinterpret_cast<const Bytef*>(raw.data()), raw.size()),
            Z_OK);
  z.resize(size);
  chunk(png, "IHDR", ihdr);
  chunk(png, "IDAT", z);
  chunk(png, "IEND", "");
  std::ofstream(path, std::ios::binary) << png;
}

TEST(RhoSource, SixteenBitPngKeepsItsPrecision) {
  const std::string dir = test::tmpDir("rho_png16");
  writePng16(dir + "/g16.png", 2, 2, {1, 2, 32769, 65535}); // top row first
  GrayImage img;
  const Status s = loadGrayImage(dir + "/g16.png", img);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(img.at(0, 0), 32769.0 / 65535.0); // bottom row; an 8-bit read could not hold this value
  EXPECT_EQ(img.at(1, 0), 1.0);
  EXPECT_EQ(img.at(0, 1), 1.0 / 65535.0);
}

TEST(RhoSource, SixteenBitImagesKeepTheirPrecision) {
  const std::string dir = test::tmpDir("rho_16");
  const std::string path = dir + "/g16.pgm";
  {
    std::ofstream out(path, std::ios::binary);
    out << "P5\n2 1\n65535\n";
    const unsigned char px[4] = {0x80, 0x01, 0xff, 0xff}; // 32769 and 65535, big-endian
    out.write(reinterpret_cast<const char*>(px), 4);
  }
  GrayImage img;
  const Status s = loadGrayImage(path, img);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_NEAR(img.at(0, 0), 32769.0 / 65535.0, 1e-12); // an 8-bit read could not hold this value
  EXPECT_EQ(img.at(1, 0), 1.0);
}

// rho -> image through the UVs -> 16-bit PNG -> rho: a constant comes back to the PNG's precision, a smooth rho
// to the raster's resolution; 8 bits round to 1/255 of the range.
TEST(RhoSource, RhoImageRoundTripThroughTheUVs) {
  const std::string dir = test::tmpDir("rho_image_roundtrip");
  TriMesh mesh;
  ASSERT_TRUE(buildTriMesh(texturedSphere(12), mesh).ok());
  ASSERT_TRUE(mesh.hasUV);
  const double scale = 5.0;
  auto roundTrip = [&](const Eigen::VectorXd& rho, int bits, int size) {
    GrayImage image, back;
    EXPECT_TRUE(rhoToImage(mesh, rho, scale, size, size, image).ok());
    EXPECT_TRUE(writeGrayPng(dir + "/rho.png", image, bits).ok());
    EXPECT_TRUE(loadGrayImage(dir + "/rho.png", back).ok());
    Eigen::VectorXd out;
    EXPECT_TRUE(rhoFromImage(mesh, back, scale, out).ok());
    return out;
  };
  const Eigen::VectorXd constant = Eigen::VectorXd::Constant(mesh.nFaces(), 1.7);
  EXPECT_LT((roundTrip(constant, 16, 256) - constant).cwiseAbs().maxCoeff(), 2 * scale / 65535.0);
  EXPECT_LT((roundTrip(constant, 8, 256) - constant).cwiseAbs().maxCoeff(), 2 * scale / 255.0);
  Eigen::VectorXd smooth(mesh.nFaces());
  for (int f = 0; f < mesh.nFaces(); ++f)
    smooth[f] = 2.0 / 3.0 * (mesh.V(mesh.F(f, 0), 2) + mesh.V(mesh.F(f, 1), 2) + mesh.V(mesh.F(f, 2), 2));
  const Eigen::VectorXd back = roundTrip(smooth, 16, 1024);
  const double rms = std::sqrt((back - smooth).squaredNorm() / static_cast<double>(smooth.size()));
  EXPECT_LT(rms, 0.01 * 4.0); // 1 % of the range [-2, 2] (measured 0.74 %, the figure in docs/formats.md)
  std::printf("smooth rho round trip: rms %.3g of range 4\n", rms);
  GrayImage unused;
  EXPECT_FALSE(rhoToImage(mesh, smooth, 0.0, 64, 64, unused).ok());
  EXPECT_FALSE(rhoToImage(mesh, smooth, scale, 0, 64, unused).ok());
  EXPECT_FALSE(writeGrayPng(dir + "/x.png", unused, 12).ok());
}

TEST(RhoSource, ClearErrors) {
  const std::string dir = test::tmpDir("rho_errors");
  GrayImage img;
  Status s = loadGrayImage(dir + "/missing.png", img);
  EXPECT_EQ(s.code, StatusCode::InvalidInput);
  EXPECT_NE(s.message.find("missing.png"), std::string::npos);
  { std::ofstream(dir + "/junk.png") << "not an image"; }
  s = loadGrayImage(dir + "/junk.png", img);
  EXPECT_EQ(s.code, StatusCode::InvalidInput);

  // An image on a mesh without texture coordinates.
  auto mesh = test::sphereMesh(2);
  ASSERT_TRUE(loadGrayImage(writeTwoRowPng(dir), img).ok());
  Eigen::VectorXd rho;
  s = rhoFromImage(*mesh, img, 5.0, rho);
  EXPECT_EQ(s.code, StatusCode::InvalidInput);
  EXPECT_NE(s.message.find("texture coordinates"), std::string::npos);

  // Per-face files: count, syntax and line numbers.
  { std::ofstream(dir + "/short.txt") << "1\n2\n"; }
  s = rhoFromFile(dir + "/short.txt", 5, rho);
  EXPECT_EQ(s.code, StatusCode::InvalidInput);
  EXPECT_NE(s.message.find("2 values"), std::string::npos);
  { std::ofstream(dir + "/bad.txt") << "# comment\n1\n\n2x\n"; }
  s = rhoFromFile(dir + "/bad.txt", 2, rho);
  EXPECT_EQ(s.code, StatusCode::InvalidInput);
  EXPECT_NE(s.message.find(":4:"), std::string::npos);
  { std::ofstream(dir + "/nan.txt") << "1\nnan\n"; }
  EXPECT_EQ(rhoFromFile(dir + "/nan.txt", 2, rho).code, StatusCode::InvalidInput);
}

TEST(RhoSource, FileRoundTripIsExact) {
  const std::string dir = test::tmpDir("rho_roundtrip");
  Eigen::VectorXd rho(4);
  rho << 0.1, -1.0 / 3.0, 1e-300, 12345.678;
  ASSERT_TRUE(writeRhoFile(dir + "/rho.txt", rho).ok());
  Eigen::VectorXd back;
  ASSERT_TRUE(rhoFromFile(dir + "/rho.txt", 4, back).ok());
  EXPECT_EQ(back, rho);
  // Subnormal doubles too (they were written and then refused as out of range), bit for bit.
  Eigen::VectorXd tiny(3);
  tiny << std::numeric_limits<double>::denorm_min(), -4.5e-310, std::numeric_limits<double>::min() / 3;
  ASSERT_TRUE(writeRhoFile(dir + "/tiny.txt", tiny).ok());
  const Status st = rhoFromFile(dir + "/tiny.txt", 3, back);
  ASSERT_TRUE(st.ok()) << st.message;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(std::memcmp(&back[i], &tiny[i], sizeof(double)), 0) << i;
  std::filesystem::remove(dir + "/tiny.txt");
  for (const auto& entry : std::filesystem::directory_iterator(dir)) // no temporary file left behind
    EXPECT_EQ(entry.path().filename(), "rho.txt");
}

// Images that claim more pixels than the limit are refused from their header, before anything is decoded (a
// 57-byte PNG header of 30000 x 30000, a 54-byte BMP of 100000 x 100000); a 16-bit colour PNM comes in gray
// (stb_image 2.27 converted its channels with the 8-bit routine: a heap overflow, found by fuzzing).
// Inputs that would take stb_image into undefined behaviour are refused before it reads them: a PNM header number
// too long for its int parser, and a PNG whose first IDAT is empty (found by the fuzzer under UBSan). An empty
// IDAT after the first one is harmless and the image reads.
TEST(RhoSource, InputsThatWouldTakeStbIntoUndefinedBehaviourAreRefused) {
  const std::string dir = test::tmpDir("rho_stb_hazards");
  std::ofstream(dir + "/long.pgm", std::ios::binary) << "P5\n# a comment\n99999999999 1\n255\n" << std::string(4, 'x');
  GrayImage img;
  Status st = loadGrayImage(dir + "/long.pgm", img);
  EXPECT_NE(st.message.find("a PNM header number of 11 digits"), std::string::npos) << st.message;
  EXPECT_FALSE(checkImageFile(dir + "/long.pgm", kMaxTexturePixels).ok());

  GrayImage small;
  small.width = 4, small.height = 2, small.values = {0, 0.25, 0.5, 0.75, 1, 1, 0, 0};
  ASSERT_TRUE(writeGrayPng(dir + "/ok.png", small).ok());
  std::ifstream in(dir + "/ok.png", std::ios::binary);
  const std::string png((std::istreambuf_iterator<char>(in)), {});
  const size_t idat = png.find("IDAT");
  ASSERT_NE(idat, std::string::npos);
  const std::string empty = std::string("\0\0\0\0IDAT", 8) + "\x35\xaf\x06\x1e"; // length 0, its CRC
  std::ofstream(dir + "/empty_first.png", std::ios::binary) << png.substr(0, idat - 4) + empty + png.substr(idat - 4);
  st = loadGrayImage(dir + "/empty_first.png", img);
  EXPECT_NE(st.message.find("first image data chunk (IDAT) is empty"), std::string::npos) << st.message;
  const size_t afterIdat =
      idat + 4 +
      ((static_cast<unsigned char>(png[idat - 4]) << 24) | (static_cast<unsigned char>(png[idat - 3]) << 16) |
       (static_cast<unsigned char>(png[idat - 2]) << 8) | static_cast<unsigned char>(png[idat - 1])) +
      4;
  std::ofstream(dir + "/empty_later.png", std::ios::binary) << png.substr(0, afterIdat) + empty + png.substr(afterIdat);
  ASSERT_TRUE(loadGrayImage(dir + "/empty_later.png", img).ok());
  EXPECT_EQ(img.width, 4);
  EXPECT_NEAR(img.at(1, 0), 0.25, 1.0 / 255); // the image as written
}

TEST(RhoSource, HugeImagesAreRefusedFromTheirHeaderAndColourPnmIsRead) {
  const std::string dir = test::tmpDir("rho_bombs");
  auto be32 = [](std::string& s, uint32_t v) {
    for (int k = 3; k >= 0; --k) s += static_cast<char>((v >> (8 * k)) & 0xff);
  };
  std::string png = "\x89PNG\r\n\x1a\n";
  be32(png, 13);
  std::string ihdr = "IHDR";
  be32(ihdr, 30000), be32(ihdr, 30000);
  ihdr += std::string("\x08\x00\x00\x00\x00", 5); // 8-bit gray
  png += ihdr;
  be32(png,
       static_cast<uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(ihdr.data()), static_cast<uInt>(ihdr.size()))));
  std::ofstream(dir + "/bomb.png", std::ios::binary) << png;
  GrayImage img;
  Status st = loadGrayImage(dir + "/bomb.png", img);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message.find("30000 x 30000"), std::string::npos) << st.message;
  EXPECT_FALSE(checkImageFile(dir + "/bomb.png", kMaxTexturePixels).ok());

  std::string bmp = "BM";
  auto le32 = [](std::string& s, uint32_t v) {
    for (int k = 0; k < 4; ++k) s += static_cast<char>((v >> (8 * k)) & 0xff);
  };
  le32(bmp, 54), le32(bmp, 0), le32(bmp, 54), le32(bmp, 40), le32(bmp, 100000), le32(bmp, 100000);
  bmp += std::string("\x01\x00\x18\x00", 4); // 1 plane, 24 bits
  for (int k = 0; k < 6; ++k) le32(bmp, 0);
  std::ofstream(dir + "/bomb.bmp", std::ios::binary) << bmp;
  st = loadGrayImage(dir + "/bomb.bmp", img);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message.find("100000 x 100000"), std::string::npos) << st.message;

  { // 16-bit P6: red, green, blue, white
    std::ofstream out(dir + "/c16.ppm", std::ios::binary);
    out << "P6\n4 1\n65535\n";
    const unsigned char px[24] = {0xff, 0xff, 0, 0, 0,    0,    0,    0,    0xff, 0xff, 0,    0,
                                  0,    0,    0, 0, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff};
    out.write(reinterpret_cast<const char*>(px), 24);
  }
  st = loadGrayImage(dir + "/c16.ppm", img);
  ASSERT_TRUE(st.ok()) << st.message;
  ASSERT_EQ(img.values.size(), 4u);
  EXPECT_NEAR(img.at(0, 0), 77.0 / 256, 1e-9);
  EXPECT_NEAR(img.at(1, 0), 150.0 / 256, 1e-9);
  EXPECT_NEAR(img.at(2, 0), 29.0 / 256, 1e-9);
  EXPECT_NEAR(img.at(3, 0), 1.0, 1e-9);
  // A truncated one reads as stb_image pads it (zeros), never past its end (the ASan run checks this).
  std::ofstream(dir + "/short16.ppm", std::ios::binary) << "P6\n4 4\n65535\n\x01\x02";
  if (loadGrayImage(dir + "/short16.ppm", img).ok()) {
    EXPECT_EQ(img.values.size(), 16u);
  }
}

} // namespace
} // namespace spin

namespace spin {
namespace {

// A BMP of 24-bit pixels, `height` negative for a top-down one, with `rows` rows of pixel data actually stored.
std::string writeBmp(const std::string& path, int width, int height, int rows, unsigned char gray) {
  const int stride = (3 * width + 3) / 4 * 4;
  std::string data(static_cast<std::size_t>(stride) * rows, static_cast<char>(gray));
  std::string h(54, '\0');
  auto put32 = [&h](int at, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) h[at + k] = static_cast<char>((v >> (8 * k)) & 0xff);
  };
  h[0] = 'B', h[1] = 'M';
  put32(2, static_cast<std::uint32_t>(54 + data.size()));
  put32(10, 54);
  put32(14, 40);
  put32(18, static_cast<std::uint32_t>(width));
  put32(22, static_cast<std::uint32_t>(height));
  h[26] = 1;  // planes
  h[28] = 24; // bits per pixel
  std::ofstream(path, std::ios::binary) << h << data;
  return path;
}

// stb gives a top-down BMP's height as stored, negative: the size check takes its magnitude, so a 58-byte file
// that claims 4 x 268 million pixels is refused from its header (taken as a negative size, it would pass the check
// and cost a minute and 6 GB to decode), and a real top-down BMP still reads.
TEST(RhoSource, ATopDownBmpIsCheckedByItsRealSize) {
  const std::string dir = test::tmpDir("rho_bmp");
  const std::string huge = writeBmp(dir + "/huge.bmp", 4, -(1 << 28), 0, 0);
  const Status s = checkImageFile(huge, kMaxRhoImagePixels);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message.find("268435456"), std::string::npos) << s.message;
  GrayImage image;
  EXPECT_FALSE(loadGrayImage(huge, image).ok());

  GrayImage small;
  ASSERT_TRUE(loadGrayImage(writeBmp(dir + "/small.bmp", 3, -2, 2, 255), small).ok());
  EXPECT_EQ(small.width, 3);
  EXPECT_EQ(small.height, 2);
  EXPECT_NEAR(small.at(1, 1), 1.0, 1e-12);
}

} // namespace
} // namespace spin
