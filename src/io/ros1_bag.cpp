// ROS 1 bag format 2.0 (docs/data.md "ROS bags"): records of a header (fields `name=value`, each
// preceded by its u32 length) and data; the chunks hold the connection and message records, the
// index section after them (at the bag header's index_pos) the connections and chunk infos.
#include <bzlib.h>
#include <lz4frame.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include "io/bag_detail.hpp"
#include "latent/core/error.hpp"

namespace latent::io {
namespace {

constexpr std::string_view kMagic = "#ROSBAG V2.0\n";
constexpr std::uint8_t kMessage = 0x02, kBagHeader = 0x03, kIndex = 0x04, kChunk = 0x05,
                       kChunkInfo = 0x06, kConnection = 0x07;
// rosbag writes chunks of about 768 KiB; a larger declared size is refused before allocating.
constexpr std::uint64_t kMaxChunk = 256ull << 20;
constexpr std::uint64_t kMaxHeader = 1ull << 20;

// md5sums of the message definitions latent decodes (from the installed sensor_msgs, geometry_msgs
// and std_msgs Python classes, `_md5sum`): another md5sum means another layout.
std::string_view expected_md5(BagMessageType t) {
  switch (t) {
    case BagMessageType::imu:
      return "6a62c6daae103f4ff57a132d6f95cec2";
    case BagMessageType::magnetic_field:
      return "2f3b0b43eed0c9501de0fa3ff89a45aa";
    case BagMessageType::vector3_stamped:
      return "7b324c7325e683bf02a9b14b01090ec7";
    case BagMessageType::float64:
      return "fdb28210bfa9d7c91146260178d9a584";
    default:
      return "";
  }
}

std::string hex(unsigned v) {
  static const char d[] = "0123456789abcdef";
  return std::string("0x") + d[(v >> 4) & 15] + d[v & 15];
}

std::uint32_t le32(const std::uint8_t* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
         std::uint32_t(p[3]) << 24;
}
std::uint64_t le64(const std::uint8_t* p) { return le32(p) | std::uint64_t(le32(p + 4)) << 32; }

// The fields of a record header (views into its bytes).
// No allocation and no initialisation of the slots: a record header has a handful of fields, and
// one is parsed per message.
struct Fields {
  static constexpr std::size_t kMax = 16;  // further fields are ignored (rosbag writes <= 8)
  struct Slot {
    const char* key;
    const char* value;
    std::uint32_t key_len;
    std::uint32_t value_len;
  };
  std::optional<std::uint8_t> op;
  Slot kv[kMax];  // the first n are set
  std::size_t n = 0;
  void set(std::string_view k, std::string_view v) {
    for (std::size_t i = 0; i < n; ++i)
      if (std::string_view(kv[i].key, kv[i].key_len) == k) {
        kv[i].value = v.data();
        kv[i].value_len = static_cast<std::uint32_t>(v.size());
        return;
      }
    if (n < kMax)
      kv[n++] = {k.data(), v.data(), static_cast<std::uint32_t>(k.size()),
                 static_cast<std::uint32_t>(v.size())};
  }
  std::string_view get(std::string_view k) const {
    for (std::size_t i = 0; i < n; ++i)
      if (std::string_view(kv[i].key, kv[i].key_len) == k) return {kv[i].value, kv[i].value_len};
    return {};
  }
};

class Ros1Reader {
 public:
  explicit Ros1Reader(const ByteSource& src) : src_(src), name_(src.name()) {}

  std::vector<BagTopic> topics();
  BagRead read(const BagReadOptions& options);

 private:
  struct Connection {
    std::string topic, type, md5;
  };
  struct Record {
    std::uint64_t offset = 0;
    std::uint64_t data_offset = 0;  // in the source, or in the chunk
    std::uint32_t data_len = 0;
    Fields fields;
  };

  // Where a record is, formatted only when an error is thrown.
  struct Where {
    std::uint64_t offset = 0;                      // record (or chunk) in the file
    std::uint64_t chunk_byte = ~std::uint64_t{0};  // record inside the chunk's data
    std::string_view section;                      // instead of an offset
    std::string str() const {
      if (!section.empty()) return std::string(section);
      if (chunk_byte == ~std::uint64_t{0}) return "record at offset " + std::to_string(offset);
      return "chunk at offset " + std::to_string(offset) + ", record at byte " +
             std::to_string(chunk_byte) + " of its data";
    }
  };
  [[noreturn]] void fail(const Where& where, const std::string& what) const {
    throw IoError(name_ + ": " + where.str() + ": " + what);
  }
  static Where at(std::uint64_t off) { return Where{off, ~std::uint64_t{0}, {}}; }

  void open();
  // Reads the record at `off` of the file: its header into header_buf_, its data left in place.
  Record file_record(std::uint64_t off, std::uint64_t end);
  Fields parse_fields(std::span<const std::uint8_t> h, const Where& where) const;
  std::uint32_t u32_field(const Fields& f, std::string_view k, const Where& where) const;
  std::uint64_t u64_field(const Fields& f, std::string_view k, const Where& where) const;
  std::span<const std::uint8_t> chunk_data(const Record& r);
  void connection(std::uint32_t id, std::span<const std::uint8_t> data, const Where& where);
  bool read_index();
  void scan_counts();
  // Calls on_message(conn, time_ns, data) for every message of every chunk, in file order.
  template <class F>
  void for_each_message(F&& on_message);

  const ByteSource& src_;
  std::string name_;
  std::uint64_t index_pos_ = 0;
  std::uint32_t conn_count_ = 0, chunk_count_ = 0;
  std::uint64_t chunks_end_ = 0;
  std::uint64_t first_record_ = 0;  // the record after the bag header  // where the chunk section
                                    // ends (index_pos or the file end)
  std::map<std::uint32_t, Connection> conns_;
  std::map<std::uint32_t, std::uint64_t> counts_;
  std::vector<std::uint8_t> header_buf_, raw_buf_;
  std::unique_ptr<std::uint8_t[]> chunk_buf_;
  std::size_t chunk_cap_ = 0;
  struct FreeLz4 {
    void operator()(LZ4F_dctx* c) const { LZ4F_freeDecompressionContext(c); }
  };
  std::unique_ptr<LZ4F_dctx, FreeLz4> lz4_;
};

Fields Ros1Reader::parse_fields(std::span<const std::uint8_t> h, const Where& where) const {
  Fields f;
  std::size_t p = 0;
  while (p < h.size()) {
    if (h.size() - p < 4) fail(where, "header field length cut short; expected 4 bytes");
    const std::uint32_t len = le32(h.data() + p);
    p += 4;
    if (len > h.size() - p)
      fail(where, "header field of " + std::to_string(len) + " bytes, but only " +
                      std::to_string(h.size() - p) + " left in the header");
    const std::string_view field(reinterpret_cast<const char*>(h.data() + p), len);
    p += len;
    const auto eq = field.find('=');
    if (eq == std::string_view::npos) fail(where, "header field without '='; expected name=value");
    const std::string_view k = field.substr(0, eq), v = field.substr(eq + 1);
    if (k == "op") {
      if (v.size() != 1)
        fail(where, "op field of " + std::to_string(v.size()) + " bytes; expected 1");
      f.op = static_cast<std::uint8_t>(v[0]);
    } else {
      f.set(k, v);
    }
  }
  if (!f.op) fail(where, "record header without an op field");
  return f;
}

std::uint32_t Ros1Reader::u32_field(const Fields& f, std::string_view k, const Where& where) const {
  const auto v = f.get(k);
  if (v.size() != 4)
    fail(where, "field '" + std::string(k) + "' of " + std::to_string(v.size()) +
                    " bytes; expected 4 (missing?)");
  return le32(reinterpret_cast<const std::uint8_t*>(v.data()));
}

std::uint64_t Ros1Reader::u64_field(const Fields& f, std::string_view k, const Where& where) const {
  const auto v = f.get(k);
  if (v.size() != 8)
    fail(where, "field '" + std::string(k) + "' of " + std::to_string(v.size()) +
                    " bytes; expected 8 (missing?)");
  return le64(reinterpret_cast<const std::uint8_t*>(v.data()));
}

Ros1Reader::Record Ros1Reader::file_record(std::uint64_t off, std::uint64_t end) {
  const Where where = at(off);
  std::uint8_t len[4];
  if (end - off < 4) fail(where, "file ends inside the record's header length (truncated bag)");
  src_.read(off, len, 4);
  const std::uint32_t hlen = le32(len);
  if (hlen > kMaxHeader || hlen > end - off - 4)
    fail(where, "header length " + std::to_string(hlen) + " runs past the end of the file (" +
                    std::to_string(src_.size()) + " bytes): truncated or corrupt bag");
  header_buf_.resize(hlen);
  src_.read(off + 4, header_buf_.data(), hlen);
  if (end - off - 4 - hlen < 4)
    fail(where, "file ends before the record's data length (truncated bag)");
  src_.read(off + 4 + hlen, len, 4);
  Record r;
  r.offset = off;
  r.data_len = le32(len);
  r.data_offset = off + 8 + hlen;
  r.fields = parse_fields(header_buf_, where);
  if (r.data_len > end - r.data_offset)
    fail(where, "op " + hex(*r.fields.op) + ": data length " + std::to_string(r.data_len) +
                    " runs past the end of the file (" + std::to_string(src_.size()) +
                    " bytes): truncated bag");
  return r;
}

void Ros1Reader::open() {
  if (src_.size() < kMagic.size())
    fail(Where{0, 0, "offset 0"}, "too short for a ROS 1 bag; expected '#ROSBAG V2.0'");
  char m[13];
  src_.read(0, m, 13);
  if (std::string_view(m, 13) != kMagic)
    fail(Where{0, 0, "offset 0"}, "expected '#ROSBAG V2.0\\n'");
  const Record r = file_record(13, src_.size());
  const Where where = at(13);
  if (*r.fields.op != kBagHeader)
    fail(where, "op code " + hex(*r.fields.op) + "; expected " + hex(kBagHeader) + " (bag header)");
  index_pos_ = u64_field(r.fields, "index_pos", where);
  conn_count_ = u32_field(r.fields, "conn_count", where);
  chunk_count_ = u32_field(r.fields, "chunk_count", where);
  const std::uint64_t first = r.data_offset + r.data_len;
  if (index_pos_ != 0 && (index_pos_ < first || index_pos_ > src_.size()))
    fail(where, "index_pos " + std::to_string(index_pos_) + " is past the end of the file (" +
                    std::to_string(src_.size()) + " bytes) or before the first chunk; expected " +
                    std::to_string(first) + "..file size (truncated bag? `rosbag reindex` it)");
  chunks_end_ = index_pos_ ? index_pos_ : src_.size();
  first_record_ = first;
}

void Ros1Reader::connection(std::uint32_t id, std::span<const std::uint8_t> data,
                            const Where& where) {
  // The data of a connection record is a header without op: parse it with a fake op field.
  Fields f;
  std::size_t p = 0;
  while (p < data.size()) {
    if (data.size() - p < 4) fail(where, "connection header cut short");
    const std::uint32_t len = le32(data.data() + p);
    p += 4;
    if (len > data.size() - p) fail(where, "connection header field runs past its record");
    const std::string_view field(reinterpret_cast<const char*>(data.data() + p), len);
    p += len;
    const auto eq = field.find('=');
    if (eq == std::string_view::npos) fail(where, "connection header field without '='");
    f.set(field.substr(0, eq), field.substr(eq + 1));
  }
  Connection c{std::string(f.get("topic")), std::string(f.get("type")),
               std::string(f.get("md5sum"))};
  if (c.topic.empty() || c.type.empty())
    fail(where, "connection " + std::to_string(id) + " without topic or type");
  const BagMessageType t = bag_message_type(c.type);
  if (t != BagMessageType::other && c.md5 != "*" && c.md5 != expected_md5(t))
    fail(where, "connection " + std::to_string(id) + " (" + c.topic + ") of type " + c.type +
                    " has md5sum " + c.md5 + "; expected " + std::string(expected_md5(t)) +
                    " (the message definition differs from the one latent decodes)");
  conns_[id] = std::move(c);
}

bool Ros1Reader::read_index() {
  if (index_pos_ == 0) return false;
  std::uint64_t off = index_pos_;
  std::uint32_t nconn = 0, nchunk = 0;
  while (off < src_.size()) {
    const Record r = file_record(off, src_.size());
    const Where where = at(off);
    if (*r.fields.op == kConnection) {
      raw_buf_.resize(r.data_len);
      src_.read(r.data_offset, raw_buf_.data(), r.data_len);
      connection(u32_field(r.fields, "conn", where), raw_buf_, where);
      ++nconn;
    } else if (*r.fields.op == kChunkInfo) {
      const std::uint64_t pos = u64_field(r.fields, "chunk_pos", where);
      if (pos < 13 || pos >= index_pos_)
        fail(where, "chunk info: chunk_pos " + std::to_string(pos) +
                        " is past the end of the chunk section; expected 13.." +
                        std::to_string(index_pos_) + " (file size " + std::to_string(src_.size()) +
                        ")");
      const std::uint32_t n = u32_field(r.fields, "count", where);
      if (std::uint64_t(n) * 8 != r.data_len)
        fail(where, "chunk info: count " + std::to_string(n) + " but " +
                        std::to_string(r.data_len) + " data bytes; expected 8 per connection");
      raw_buf_.resize(r.data_len);
      src_.read(r.data_offset, raw_buf_.data(), r.data_len);
      for (std::uint32_t k = 0; k < n; ++k)
        counts_[le32(raw_buf_.data() + 8 * k)] += le32(raw_buf_.data() + 8 * k + 4);
      ++nchunk;
    } else {
      fail(where, "op code " + hex(*r.fields.op) + " in the index section; expected " +
                      hex(kConnection) + " (connection) or " + hex(kChunkInfo) + " (chunk info)");
    }
    off = r.data_offset + r.data_len;
  }
  if (nconn != conn_count_ || nchunk != chunk_count_)
    fail(at(13), "bag header declares " + std::to_string(conn_count_) + " connection(s) and " +
                     std::to_string(chunk_count_) + " chunk(s), the index holds " +
                     std::to_string(nconn) + " and " + std::to_string(nchunk));
  for (const auto& [id, n] : counts_)
    if (!conns_.contains(id))
      fail(Where{0, 0, "index section"}, "chunk info counts messages of connection " +
                                             std::to_string(id) +
                                             ", which has no connection record");
  return true;
}

std::span<const std::uint8_t> Ros1Reader::chunk_data(const Record& r) {
  const Where where = at(r.offset);
  const std::string_view comp = r.fields.get("compression");
  const std::uint32_t size = u32_field(r.fields, "size", where);
  if (comp == "none") {
    if (size != r.data_len)
      fail(where, "chunk declares an uncompressed size of " + std::to_string(size) +
                      " bytes but holds " + std::to_string(r.data_len) +
                      " (compression none); expected them equal");
  } else if (comp != "bz2" && comp != "lz4") {
    fail(where, "chunk compression '" + std::string(comp) + "'; expected none, bz2 or lz4");
  }
  // LZ4 expands at most 255-fold; bz2 only within kMaxChunk (its ratio is not bounded usefully).
  const std::uint64_t max_size =
      comp == "lz4" ? std::min<std::uint64_t>(kMaxChunk, 256ull * r.data_len + 65536) : kMaxChunk;
  if (size > max_size)
    fail(where, "chunk declares an uncompressed size of " + std::to_string(size) +
                    " bytes; expected at most " + std::to_string(max_size) + " for " +
                    std::to_string(r.data_len) + " bytes of " + std::string(comp) + " data");
  if (size > chunk_cap_) {
    chunk_buf_.reset(new std::uint8_t[size]);
    chunk_cap_ = size;
  }
  if (comp == "none") {
    src_.read(r.data_offset, chunk_buf_.get(), size);
    return {chunk_buf_.get(), size};
  }
  raw_buf_.resize(r.data_len);
  src_.read(r.data_offset, raw_buf_.data(), r.data_len);
  std::size_t got = 0;
  if (comp == "bz2") {
    unsigned int out_len = size;
    const int rc =
        BZ2_bzBuffToBuffDecompress(reinterpret_cast<char*>(chunk_buf_.get()), &out_len,
                                   reinterpret_cast<char*>(raw_buf_.data()), r.data_len, 0, 0);
    if (rc == BZ_OUTBUFF_FULL)
      fail(where, "bz2 chunk decompresses to more than its declared size of " +
                      std::to_string(size) + " bytes");
    if (rc != BZ_OK) fail(where, "corrupt bz2 chunk (libbz2 error " + std::to_string(rc) + ")");
    got = out_len;
  } else {
    // One context for every chunk: a context per chunk allocates (and faults in) its block
    // buffers each time, which cost more than the decompression.
    if (!lz4_) {
      LZ4F_dctx* ctx = nullptr;
      if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION)))
        fail(where, "cannot create an lz4 decompression context");
      lz4_.reset(ctx);
    }
    LZ4F_dctx* ctx = lz4_.get();
    LZ4F_resetDecompressionContext(ctx);  // after an error in an earlier chunk
    std::size_t in_pos = 0;
    for (;;) {
      // Once the declared size is reached, a scratch buffer catches any further output.
      std::uint8_t scratch[64];
      const bool full = got == size;
      std::size_t in_n = r.data_len - in_pos;
      std::size_t out_n = full ? sizeof scratch : size - got;
      const std::size_t hint = LZ4F_decompress(ctx, full ? scratch : chunk_buf_.get() + got, &out_n,
                                               raw_buf_.data() + in_pos, &in_n, nullptr);
      if (LZ4F_isError(hint))
        fail(where, std::string("corrupt lz4 chunk (") + LZ4F_getErrorName(hint) + ")");
      in_pos += in_n;
      if (full && out_n > 0)
        fail(where, "chunk declares an uncompressed size of " + std::to_string(size) +
                        " bytes but decompresses to more (lz4)");
      if (!full) got += out_n;
      if (hint == 0) break;  // end of the frame
      if (in_n == 0 && out_n == 0)
        fail(where, "lz4 chunk ends inside its frame after " + std::to_string(got) + " of " +
                        std::to_string(size) + " declared bytes (truncated or corrupt)");
    }
  }
  if (got != size)
    fail(where, "chunk declares an uncompressed size of " + std::to_string(size) +
                    " bytes but decompresses to " + std::to_string(got) + " (" + std::string(comp) +
                    ")");
  return {chunk_buf_.get(), size};
}

template <class F>
void Ros1Reader::for_each_message(F&& on_message) {
  std::uint64_t off = first_record_;
  while (off < chunks_end_) {
    const Record r = file_record(off, chunks_end_);
    const std::uint8_t op = *r.fields.op;
    if (op == kChunk) {
      const auto data = chunk_data(r);
      std::size_t p = 0;
      while (p < data.size()) {
        const Where where{off, p, {}};
        if (data.size() - p < 4) fail(where, "record header length cut short");
        const std::uint32_t hlen = le32(data.data() + p);
        if (hlen > data.size() - p - 4) fail(where, "record header runs past the chunk");
        const auto h = data.subspan(p + 4, hlen);
        p += 4 + hlen;
        if (data.size() - p < 4) fail(where, "record data length cut short");
        const std::uint32_t dlen = le32(data.data() + p);
        p += 4;
        if (dlen > data.size() - p)
          fail(where, "record data of " + std::to_string(dlen) + " bytes runs past the chunk");
        const auto d = data.subspan(p, dlen);
        p += dlen;
        const Fields f = parse_fields(h, where);
        if (*f.op == kMessage) {
          const std::uint32_t conn = u32_field(f, "conn", where);
          const std::uint64_t t = u64_field(f, "time", where);
          const std::uint32_t sec = static_cast<std::uint32_t>(t), nsec = t >> 32;
          if (nsec >= 1'000'000'000u)
            fail(where, "record time nanoseconds " + std::to_string(nsec) + "; expected < 1e9");
          on_message(conn, std::int64_t(sec) * 1'000'000'000 + nsec, d, where);
        } else if (*f.op == kConnection) {
          connection(u32_field(f, "conn", where), d, where);
        } else {
          fail(where, "op code " + hex(*f.op) + " inside a chunk; expected " + hex(kMessage) +
                          " (message data) or " + hex(kConnection) + " (connection)");
        }
      }
    } else if (op != kIndex && !(index_pos_ == 0 && (op == kConnection || op == kChunkInfo))) {
      fail(at(off), "op code " + hex(op) + "; expected " + hex(kChunk) + " (chunk) or " +
                        hex(kIndex) + " (index data)");
    }
    off = r.data_offset + r.data_len;
  }
}

void Ros1Reader::scan_counts() {
  counts_.clear();
  for_each_message(
      [&](std::uint32_t conn, std::int64_t, std::span<const std::uint8_t>, const Where& where) {
        if (!conns_.contains(conn))
          fail(where,
               "message of connection " + std::to_string(conn) + " before its connection record");
        ++counts_[conn];
      });
}

std::vector<BagTopic> Ros1Reader::topics() {
  open();
  if (!read_index()) scan_counts();
  std::vector<BagTopic> out;
  for (const auto& [id, c] : conns_) {
    bool merged = false;
    for (auto& t : out)
      if (t.name == c.topic && t.type == c.type) {
        t.count += counts_[id];
        merged = true;
      }
    if (!merged) out.push_back({c.topic, c.type, counts_[id]});
  }
  return out;
}

BagRead Ros1Reader::read(const BagReadOptions& options) {
  std::vector<BagTopic> all = topics();
  const BagTopic& t = detail::choose_topic(all, options.topic, name_);
  const BagMessageType type = bag_message_type(t.type);
  std::set<std::uint32_t> ids;
  for (const auto& [id, c] : conns_)
    if (c.topic == t.name) ids.insert(id);
  detail::BagColumns cols(type);
  // The index's count, but never more than the file has bytes (a corrupt count must not allocate).
  cols.reserve(std::min<std::uint64_t>(t.count, src_.size()));
  const bool header = type != BagMessageType::float64;
  const std::string what = "message of topic " + t.name + " (" + t.type + ")";
  for_each_message([&](std::uint32_t conn, std::int64_t time_ns, std::span<const std::uint8_t> d,
                       const Where& where) {
    if (!ids.contains(conn)) {
      if (!conns_.contains(conn))
        fail(where,
             "message of connection " + std::to_string(conn) + ", which has no connection record");
      // A connection first seen in this chunk that publishes the same topic.
      if (conns_[conn].topic != t.name) return;
      if (conns_[conn].type != t.type)
        fail(where, "connection " + std::to_string(conn) + " publishes " + t.name + " as " +
                        conns_[conn].type + "; expected " + t.type);
      ids.insert(conn);
    }
    std::int64_t stamp = 0;
    try {
      stamp = decode_ros1_message(type, d, cols.row(), what);
    } catch (const IoError& e) {
      fail(where, e.what());
    }
    cols.commit(header ? stamp : time_ns);
  });
  if (cols.size() != t.count && index_pos_ != 0)
    fail(Where{0, 0, "index section"}, "topic " + t.name + " has " + std::to_string(t.count) +
                                           " messages in the index but " +
                                           std::to_string(cols.size()) + " in the chunks");
  return cols.finish(t.name, t.type, std::move(all), name_, header);
}

}  // namespace

std::vector<BagTopic> list_ros1_topics(const ByteSource& src) { return Ros1Reader(src).topics(); }

BagRead read_ros1_bag(const ByteSource& src, const BagReadOptions& options) {
  return Ros1Reader(src).read(options);
}

}  // namespace latent::io
