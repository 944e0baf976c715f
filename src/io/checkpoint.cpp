#include "io/checkpoint.hpp"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string_view>

#include "core/byte_stream.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "scene/scene_loader.hpp"

namespace fs = std::filesystem;

namespace mixsph {

namespace {

constexpr char kMagic[8] = {'M', 'I', 'X', 'S', 'P', 'H', 'C', 'K'};
constexpr std::size_t kHeaderBytes = 8 + 4 * 4 + 8 + 8 + 8;  // magic, 4 u32, step, time, payload length
constexpr const char* kPrefix = "checkpoint_";
constexpr const char* kExtension = ".mixck";

std::uint32_t crc(const std::byte* data, std::size_t n) {
  uLong c = crc32(0L, Z_NULL, 0);
  // zlib takes lengths as uInt: feed it in pieces of at most 1 GiB.
  for (std::size_t done = 0; done < n;) {
    const std::size_t piece = std::min<std::size_t>(n - done, std::size_t(1) << 30);
    c = crc32(c, reinterpret_cast<const Bytef*>(data + done), uInt(piece));
    done += piece;
  }
  return std::uint32_t(c);
}

std::string precisionName(std::uint32_t realBytes) {
  return realBytes == 4 ? "float" : realBytes == 8 ? "double" : std::to_string(realBytes) + "-byte";
}

}  // namespace

std::uint32_t sceneHash(const Scene& scene) {
  const std::string text = resolvedScene(scene).dump();
  return crc(reinterpret_cast<const std::byte*>(text.data()), text.size());
}

namespace {

// The magic and the header of a checkpoint of `payloadBytes`.
std::vector<std::byte> encodeHeader(const CheckpointHeader& header, std::uint64_t payloadBytes) {
  ByteWriter out;
  out.putBytes(kMagic, sizeof kMagic);
  out.put(header.version);
  out.put(header.realBytes);
  out.put(header.phases);
  out.put(header.sceneHash);
  out.put(header.step);
  out.put(header.time);
  out.put(payloadBytes);
  return std::move(out.bytes());
}

// The CRC-32 of the header and the payload, as the file's last 4 bytes.
std::array<std::byte, 4> trailer(const std::vector<std::byte>& head, const std::vector<std::byte>& payload) {
  uLong c = crc(head.data(), head.size());
  c = crc32_combine(c, crc(payload.data(), payload.size()), z_off_t(payload.size()));
  const std::uint32_t sum = std::uint32_t(c);
  std::array<std::byte, 4> out;
  std::memcpy(out.data(), &sum, 4);
  return out;
}

}  // namespace

std::vector<std::byte> encodeCheckpoint(const CheckpointHeader& header, const std::vector<std::byte>& payload) {
  const std::vector<std::byte> head = encodeHeader(header, payload.size());
  const auto sum = trailer(head, payload);
  std::vector<std::byte> out = head;
  out.insert(out.end(), payload.begin(), payload.end());
  out.insert(out.end(), sum.begin(), sum.end());
  return out;
}

std::vector<std::byte> readCheckpoint(const std::string& path, const CheckpointHeader& expected,
                                      CheckpointHeader& header) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError(path + ": cannot be opened");
  std::vector<std::byte> bytes;
  in.seekg(0, std::ios::end);
  bytes.resize(std::size_t(in.tellg()));
  in.seekg(0);
  in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size()));
  if (!in) throw CheckpointError(path + ": cannot be read");
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw CheckpointError(path + ": not a mixsph checkpoint");
  if (bytes.size() < kHeaderBytes + 4)
    throw CheckpointError(path + ": truncated (" + std::to_string(bytes.size()) + " bytes, shorter than its header)");
  ByteReader r(std::span<const std::byte>(bytes).subspan(sizeof kMagic));
  header.version = r.get<std::uint32_t>();
  header.realBytes = r.get<std::uint32_t>();
  header.phases = r.get<std::uint32_t>();
  header.sceneHash = r.get<std::uint32_t>();
  header.step = r.get<std::uint64_t>();
  header.time = r.get<double>();
  const auto length = r.get<std::uint64_t>();
  // (length is compared first: a damaged one may be near 2^64 and overflow the sum.)
  if (length > bytes.size() || kHeaderBytes + length + 4 > bytes.size())
    throw CheckpointError(path + ": truncated (" + std::to_string(bytes.size()) + " bytes of " +
                          std::to_string(kHeaderBytes + length + 4) + ")");
  if (kHeaderBytes + length + 4 < bytes.size()) throw CheckpointError(path + ": longer than its header says (damaged)");
  std::uint32_t stored;
  std::memcpy(&stored, bytes.data() + kHeaderBytes + length, 4);
  if (crc(bytes.data(), kHeaderBytes + length) != stored)
    throw CheckpointError(path + ": bad checksum (the file is damaged)");
  if (header.version != expected.version)
    throw CheckpointError(path + ": format version " + std::to_string(header.version) + ", this build reads " +
                          std::to_string(expected.version));
  if (header.realBytes != expected.realBytes)
    throw CheckpointError(path + ": written by a " + precisionName(header.realBytes) +
                          " build, this one is " + precisionName(expected.realBytes));
  if (header.phases != expected.phases)
    throw CheckpointError(path + ": " + std::to_string(header.phases) + " phases, the scene has " +
                          std::to_string(expected.phases));
  if (header.sceneHash != expected.sceneHash)
    throw CheckpointError(path + ": written for another scene than the run's scene.json (scene hash differs)");
  return {bytes.begin() + kHeaderBytes, bytes.begin() + kHeaderBytes + std::ptrdiff_t(length)};
}

std::vector<std::string> checkpointFiles(const std::string& runDir) {
  std::vector<std::pair<std::string, std::string>> found;  // (name, path)
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(fs::path(runDir) / "checkpoints", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(kPrefix, 0) == 0 && entry.path().extension() == kExtension)
      found.emplace_back(name, entry.path().string());
  }
  // Names hold the step with a fixed number of digits: their order is the steps' order.
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<std::string> paths;
  for (auto& f : found) paths.push_back(std::move(f.second));
  return paths;
}

std::string writeCheckpoint(const std::string& runDir, const CheckpointHeader& header,
                            const std::vector<std::byte>& payload, std::size_t keep) {
  const fs::path dir = fs::path(runDir) / "checkpoints";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw WriteError(dir.string(), ec.message());
  char name[64];
  std::snprintf(name, sizeof name, "%s%012llu%s", kPrefix, static_cast<unsigned long long>(header.step), kExtension);
  const std::string path = (dir / name).string();
  // Written in three pieces: the payload is not copied (it is most of a run's memory).
  const std::vector<std::byte> head = encodeHeader(header, payload.size());
  const auto sum = trailer(head, payload);
  auto text = [](const std::byte* p, std::size_t n) { return std::string_view(reinterpret_cast<const char*>(p), n); };
  const std::string_view pieces[] = {text(head.data(), head.size()), text(payload.data(), payload.size()),
                                     text(sum.data(), sum.size())};
  writeFileAtomically(path, pieces, Durability::Durable);
  const std::vector<std::string> all = checkpointFiles(runDir);
  for (std::size_t i = keep; i < all.size(); ++i) fs::remove(all[i], ec);
  return path;
}

}  // namespace mixsph
