// The strict pre-parser of sealed graspmap HDF5 files (hdf5::check_structure): graspmap walks the
// HDF5 structure itself, with every offset and size checked against the file, before HDF5 opens
// it. HDF5 1.10.8 trusts the sizes and versions it decodes (a layout message of an older version
// made it divide by zero, a message running past its header chunk made it read past its buffer,
// a header chunk size of gigabytes made it allocate them: docs/RELIABILITY.md), and Debian's
// library cannot be replaced. So only what Writer writes is let through: HDF5's earliest file
// format (superblock 0, object headers 1, symbol-table groups, layout messages 3, v1 B-trees),
// integers, IEEE floats and fixed-length strings (variable-length strings only in the legacy
// grasp maps a user trusts). Field offsets follow the HDF5 File Format Specification (version 2,
// sections II-IV); the whitelist is what the writer's own files hold (h5debug of them).
// Calls no HDF5 function.

#include <algorithm>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "graspmap/core/error.hpp"
#include "graspmap/core/hdf5_file.hpp"

namespace graspmap::hdf5 {

namespace {

constexpr std::uint64_t kUndefined = ~std::uint64_t{0};

// The superblock (version 0) and the parameters HDF5 writes by default, which fix the sizes of
// the B-tree and symbol-table nodes the walk reads.
constexpr std::uint64_t kSuperblockBytes = 96;
constexpr std::uint64_t kGroupLeafK = 4;       // entries of a symbol-table node: 2K
constexpr std::uint64_t kGroupInternalK = 16;  // children of a group B-tree node: 2K
constexpr std::uint64_t kChunkIndexK = 32;     // children of a chunk B-tree node: 2K (v0 fixed)
constexpr std::uint64_t kSymbolNodeBytes = 8 + 2 * kGroupLeafK * 40;
constexpr std::uint64_t kLocalHeapFreeNull = 1;  // HDF5's "no free block" in a local heap
// The formats nest groups one deep and write tiny B-trees; these bound a crafted file's depth.
constexpr int kMaxGroupDepth = 8;
constexpr int kMaxTreeLevel = 16;
constexpr int kMaxRank = 32;  // HDF5's own limit (H5S_MAX_RANK)
// Fletcher-32, the one filter the writer uses (Storage::checksummed), appends 4 bytes a chunk.
constexpr std::uint16_t kFletcher32 = 3;
constexpr std::uint64_t kFletcher32Bytes = 4;

// Object header message types the writer's files hold.
enum MessageType : std::uint16_t {
  kNil = 0x0000,
  kDataspace = 0x0001,
  kDatatype = 0x0003,
  kFillValue = 0x0005,
  kLayout = 0x0008,
  kFilterPipeline = 0x000B,
  kAttribute = 0x000C,
  kContinuation = 0x0010,
  kSymbolTable = 0x0011,
  kModificationTime = 0x0012,  // not written (no times tracked); in files of older writers
};

std::uint64_t padded8(std::uint64_t n) {
  return (n + 7) / 8 * 8;
}

/// Bytes read from the file and the byte of the file where they start.
struct Block {
  std::string bytes;
  std::uint64_t at = 0;
  std::uint64_t size() const { return bytes.size(); }
};

/// One object header message: its type, flags and data.
struct Message {
  std::uint16_t type = 0;
  std::uint8_t flags = 0;
  Block data;
};

/// A decoded datatype message.
struct Datatype {
  int type_class = 0;
  std::uint64_t size = 0;  ///< bytes a value takes in the file
};

/// A decoded dataspace message.
struct Dataspace {
  std::vector<std::uint64_t> dims;  ///< empty: scalar
  std::uint64_t elements = 1;
};

class Walk {
 public:
  Walk(const std::filesystem::path& path, Text strings) : path_(path.string()), strings_(strings) {
    std::error_code ec;
    file_bytes_ = std::filesystem::file_size(path, ec);
    if (ec) throw FileError(path_, "cannot read the file");
    in_.open(path, std::ios::binary);
    if (!in_) throw FileError(path_, "cannot read the file");
  }

  void run() {
    const std::uint64_t root = superblock();
    object(root, "/", 0, &root_stab_);
  }

 private:
  [[noreturn]] void damaged(const std::string& what, std::uint64_t at) const {
    throw FileError(
        path_, "the file's HDF5 structure is damaged: " + what + " at byte " + std::to_string(at));
  }

  /// The little-endian unsigned of `width` bytes at `offset` of `block`.
  std::uint64_t get(const Block& block, std::uint64_t offset, int width,
                    const std::string& what) const {
    if (offset > block.size() || block.size() - offset < static_cast<std::uint64_t>(width))
      damaged(what + " runs past its structure", block.at + std::min(offset, block.size()));
    std::uint64_t value = 0;
    for (int i = width - 1; i >= 0; --i)
      value = value << 8 | static_cast<unsigned char>(block.bytes[offset + i]);
    return value;
  }

  /// The file's byte of a structure of `size` bytes at HDF5 address `address` (relative to the
  /// superblock), which must lie inside the file; `field_at` is where the address was read.
  std::uint64_t locate(std::uint64_t address, std::uint64_t size, const std::string& what,
                       std::uint64_t field_at) const {
    if (address == kUndefined) damaged("no address for " + what, field_at);
    if (address > file_bytes_ - kSealBytes || size > file_bytes_ - kSealBytes - address)
      damaged(what + " (" + std::to_string(size) + " bytes at address " + std::to_string(address) +
                  ") lies past the end of the file",
              field_at);
    return kSealBytes + address;
  }

  Block read(std::uint64_t at, std::uint64_t size) {
    Block block;
    block.at = at;
    block.bytes.resize(size);
    in_.seekg(static_cast<std::streamoff>(at));
    in_.read(block.bytes.data(), static_cast<std::streamsize>(size));
    if (!in_) throw FileError(path_, "cannot read the file");
    return block;
  }

  /// Marks [at, at + size) of the file as used by `what`: no two structures may share a byte
  /// (the writer's never do), which also stops a walk from going round in circles.
  void claim(std::uint64_t at, std::uint64_t size, const std::string& what) {
    if (size == 0) return;
    auto next = claimed_.lower_bound(at);
    if (next != claimed_.end() && next->first < at + size)
      damaged(what + " overlaps another structure", at);
    if (next != claimed_.begin() && std::prev(next)->second > at)
      damaged(what + " overlaps another structure", at);
    claimed_.emplace(at, at + size);
  }

  // ---- superblock ----

  /// Checks the superblock; returns the root group's object header address.
  std::uint64_t superblock() {
    const std::uint64_t at = kSealBytes;
    if (file_bytes_ < at + kSuperblockBytes) damaged("no HDF5 superblock after the seal", at);
    const Block sb = read(at, kSuperblockBytes);
    if (sb.bytes.compare(0, 8, "\x89HDF\r\n\x1a\n", 8) != 0)
      damaged("no HDF5 signature after the seal", at);
    auto byte = [&](std::uint64_t offset) { return get(sb, offset, 1, "the superblock"); };
    if (byte(8) != 0)
      damaged("superblock version " + std::to_string(byte(8)) + " (graspmap writes 0)", at + 8);
    for (std::uint64_t offset = 9; offset <= 12; ++offset)
      if (byte(offset) != 0) damaged("a superblock version field is not 0", at + offset);
    if (byte(13) != 8 || byte(14) != 8)
      damaged("offsets or lengths of other than 8 bytes", at + 13);
    if (get(sb, 16, 2, "") != kGroupLeafK || get(sb, 18, 2, "") != kGroupInternalK)
      damaged("group B-tree parameters other than HDF5's defaults", at + 16);
    if (get(sb, 20, 4, "") != 0) damaged("file consistency flags set", at + 20);
    if (get(sb, 24, 8, "") != kSealBytes)
      damaged("a base address other than the superblock's", at + 24);
    if (get(sb, 32, 8, "") != kUndefined || get(sb, 48, 8, "") != kUndefined)
      damaged("a free-space or driver block (graspmap writes none)", at + 32);
    const std::uint64_t eof = get(sb, 40, 8, "");
    if (eof != file_bytes_)
      damaged("end-of-file address " + std::to_string(eof) + " in a file of " +
                  std::to_string(file_bytes_) + " bytes",
              at + 40);
    claim(0, kSealBytes + kSuperblockBytes, "the superblock");
    // The root group's symbol-table entry caches its B-tree and heap addresses; they must be
    // the root header's own.
    if (get(sb, 72, 4, "") != 1) damaged("the root group's entry caches no symbol table", at + 72);
    root_stab_ = {get(sb, 80, 8, ""), get(sb, 88, 8, "")};
    return get(sb, 64, 8, "");
  }

  // ---- object headers ----

  /// The messages of the version-1 object header at `address`, with its continuation chunks;
  /// every message inside its chunk, the chunks tiled by messages exactly.
  std::vector<Message> header_messages(std::uint64_t address, const std::string& name,
                                       std::uint64_t field_at) {
    const std::string what = "the object header of " + name;
    const std::uint64_t at = locate(address, 16, what, field_at);
    const Block prefix = read(at, 16);
    if (const auto version = get(prefix, 0, 1, what); version != 1)
      damaged(what + " has version " + std::to_string(version) + " (graspmap writes 1)", at);
    const std::uint64_t count = get(prefix, 2, 2, what);
    if (get(prefix, 4, 4, what) != 1) damaged(what + " has a link count other than 1", at + 4);
    struct Chunk {
      std::uint64_t at, size;
    };
    std::vector<Chunk> chunks{{at + 16, get(prefix, 8, 4, what)}};
    // The first chunk follows the 16-byte prefix: its size must fit in the file.
    if (chunks[0].size > file_bytes_ - at - 16)
      damaged(what + " declares a chunk of " + std::to_string(chunks[0].size) +
                  " bytes, past the end of the file",
              at + 8);
    claim(at, 16 + chunks[0].size, what);
    std::vector<Message> messages;
    for (std::size_t c = 0; c < chunks.size(); ++c) {
      const Chunk chunk = chunks[c];
      if (chunk.size == 0 || chunk.size % 8 != 0)
        damaged(what + " has a chunk of " + std::to_string(chunk.size) + " bytes", chunk.at);
      const Block bytes = read(chunk.at, chunk.size);
      std::uint64_t p = 0;
      while (p < chunk.size) {
        if (chunk.size - p < 8)
          damaged("a message header overruns " + what + "'s chunk", chunk.at + p);
        Message message;
        message.type = static_cast<std::uint16_t>(get(bytes, p, 2, what));
        const std::uint64_t size = get(bytes, p + 2, 2, what);
        message.flags = static_cast<std::uint8_t>(get(bytes, p + 4, 1, what));
        if (size > chunk.size - p - 8)
          damaged("a message of type " + std::to_string(message.type) + " (" +
                      std::to_string(size) + " bytes) overruns " + what + "'s chunk",
                  chunk.at + p);
        if (size % 8 != 0) damaged("a message size that is not a multiple of 8", chunk.at + p);
        // Bit 0 (constant) only: no shared messages, nothing HDF5 must fail on or rewrite.
        if ((message.flags & ~1u) != 0)
          damaged("message flags " + std::to_string(message.flags) + " in " + what,
                  chunk.at + p + 4);
        message.data.at = chunk.at + p + 8;
        message.data.bytes = bytes.bytes.substr(p + 8, size);
        if (message.type == kContinuation) {
          const std::uint64_t next = get(message.data, 0, 8, "a continuation message");
          const std::uint64_t length = get(message.data, 8, 8, "a continuation message");
          const std::uint64_t next_at =
              locate(next, length, "a continuation chunk of " + name, message.data.at);
          claim(next_at, length, "a continuation chunk of " + name);
          chunks.push_back({next_at, length});
        }
        messages.push_back(std::move(message));
        if (messages.size() > count)
          damaged(what + " holds more messages than its count of " + std::to_string(count),
                  chunk.at + p);
        p += 8 + size;
      }
    }
    if (messages.size() != count)
      damaged(what + " holds " + std::to_string(messages.size()) + " messages, its count says " +
                  std::to_string(count),
              at + 2);
    return messages;
  }

  /// A group's B-tree and local heap addresses.
  struct SymbolTable {
    std::uint64_t btree = kUndefined, heap = kUndefined;
    bool operator==(const SymbolTable& other) const {
      return btree == other.btree && heap == other.heap;
    }
  };

  /// The object at `address`: a group or a dataset. `cached` (not null): the symbol-table
  /// addresses its parent's entry caches for it, which make it a group.
  void object(std::uint64_t address, const std::string& name, int depth, const SymbolTable* cached,
              std::uint64_t field_at = kSealBytes + 64) {
    const std::vector<Message> messages = header_messages(address, name, field_at);
    bool group = false, dataset = false;
    for (const Message& m : messages) {
      group = group || m.type == kSymbolTable;
      dataset = dataset || m.type == kLayout;
    }
    if (group == dataset) damaged(name + " is neither a group nor a dataset", kSealBytes + address);
    if (group)
      group_object(messages, name, depth, cached, kSealBytes + address);
    else if (cached)
      damaged("the entry of " + name + " caches a group's addresses for a dataset", field_at);
    else
      dataset_object(messages, name, kSealBytes + address);
  }

  void common_message(const Message& m, const std::string& name) {
    if (m.type == kModificationTime) {
      if (get(m.data, 0, 1, "a modification time message") != 1 || m.data.size() < 8)
        damaged("a modification time message of " + name + " not of version 1", m.data.at);
      return;
    }
    if (m.type != kNil && m.type != kContinuation)
      damaged("a message of type " + std::to_string(m.type) + " in " + name +
                  " (not one graspmap writes there)",
              m.data.at - 8);
  }

  // ---- groups ----

  void group_object(const std::vector<Message>& messages, const std::string& name, int depth,
                    const SymbolTable* cached, std::uint64_t at) {
    if (depth > kMaxGroupDepth) damaged("groups nested too deep", at);
    SymbolTable table;
    int tables = 0;
    std::set<std::string> attributes;
    for (const Message& m : messages) {
      if (m.type == kSymbolTable) {
        table = {get(m.data, 0, 8, "a symbol table message"),
                 get(m.data, 8, 8, "a symbol table message")};
        ++tables;
      } else if (m.type == kAttribute) {
        attribute(m, name, attributes);
      } else {
        common_message(m, name);
      }
    }
    if (tables != 1) damaged(name + " has " + std::to_string(tables) + " symbol tables", at);
    if (cached && !(*cached == table))
      damaged("the entry of " + name + " caches other symbol-table addresses than its header's",
              at);
    const Block heap = local_heap(table.heap, name, at);
    group_tree(table.btree, heap, name, depth, -1, at);
  }

  /// The data segment of the local heap (the group's names) at `address`, its free list checked.
  Block local_heap(std::uint64_t address, const std::string& name, std::uint64_t field_at) {
    const std::string what = "the local heap of " + name;
    const std::uint64_t at = locate(address, 32, what, field_at);
    const Block prefix = read(at, 32);
    if (prefix.bytes.compare(0, 4, "HEAP") != 0 || get(prefix, 4, 4, what) != 0)
      damaged(what + " has no HEAP signature of version 0", at);
    const std::uint64_t size = get(prefix, 8, 8, what);
    std::uint64_t free = get(prefix, 16, 8, what);
    claim(at, 32, what);
    const std::uint64_t data_at = locate(get(prefix, 24, 8, what), size, what + "'s data", at + 24);
    if (size == 0) damaged(what + " is empty", at + 8);
    claim(data_at, size, what + "'s data");
    Block data = read(data_at, size);
    // HDF5 walks the free list when it loads the heap, trusting its offsets and sizes.
    std::set<std::uint64_t> seen;
    std::uint64_t free_bytes = 0;
    while (free != kLocalHeapFreeNull && free != kUndefined) {
      if (free % 8 != 0 || free > size || size - free < 16)
        damaged(what + " has a free block outside it", data_at + std::min(free, size));
      const std::uint64_t block = get(data, free + 8, 8, what);
      if (block < 16 || block > size - free || !seen.insert(free).second ||
          (free_bytes += block) > size)
        damaged(what + " has a damaged free list", data_at + free);
      free = get(data, free, 8, what);
    }
    return data;
  }

  /// The NUL-terminated name at `offset` of a group's heap.
  std::string heap_name(const Block& heap, std::uint64_t offset, std::uint64_t field_at) const {
    if (offset >= heap.size()) damaged("a name offset past the group's heap", field_at);
    const std::size_t end = heap.bytes.find('\0', offset);
    if (end == std::string::npos) damaged("a name without its terminating NUL", heap.at + offset);
    return heap.bytes.substr(offset, end - offset);
  }

  /// The group B-tree node (type 0) at `address`, at `level` (-1: the root, any level).
  void group_tree(std::uint64_t address, const Block& heap, const std::string& name, int depth,
                  int level, std::uint64_t field_at) {
    const std::string what = "a B-tree node of " + name;
    constexpr std::uint64_t kBytes = 24 + (2 * kGroupInternalK + 1) * 8 + 2 * kGroupInternalK * 8;
    const std::uint64_t at = locate(address, kBytes, what, field_at);
    const Block node = read(at, kBytes);
    const int node_level = tree_node(node, 0, level, 2 * kGroupInternalK, what);
    claim(at, kBytes, what);
    const std::uint64_t entries = get(node, 6, 2, what);
    for (std::uint64_t i = 0; i <= entries; ++i)  // the keys: offsets of names in the heap
      heap_name(heap, get(node, 24 + 16 * i, 8, what), at + 24 + 16 * i);
    for (std::uint64_t i = 0; i < entries; ++i) {
      const std::uint64_t child_at = at + 32 + 16 * i;
      const std::uint64_t child = get(node, 32 + 16 * i, 8, what);
      if (node_level > 0)
        group_tree(child, heap, name, depth, node_level - 1, child_at);
      else
        symbol_node(child, heap, name, depth, child_at);
    }
  }

  /// The header of a v1 B-tree node of `type`; returns its level.
  int tree_node(const Block& node, int type, int level, std::uint64_t max_entries,
                const std::string& what) const {
    if (node.bytes.compare(0, 4, "TREE") != 0 ||
        get(node, 4, 1, what) != static_cast<std::uint64_t>(type))
      damaged(what + " has no TREE signature of type " + std::to_string(type), node.at);
    const int node_level = static_cast<int>(get(node, 5, 1, what));
    if ((level >= 0 && node_level != level) || node_level > kMaxTreeLevel)
      damaged(what + " is at level " + std::to_string(node_level) +
                  (level >= 0 ? ", its parent's child at " + std::to_string(level) : ""),
              node.at + 5);
    if (get(node, 6, 2, what) > max_entries)
      damaged(what + " holds more entries than a node can", node.at + 6);
    for (std::uint64_t sibling : {get(node, 8, 8, what), get(node, 16, 8, what)})
      if (sibling != kUndefined) locate(sibling, 8, what + "'s sibling", node.at + 8);
    return node_level;
  }

  /// A symbol-table node (SNOD): the group's entries, each an object walked in turn.
  void symbol_node(std::uint64_t address, const Block& heap, const std::string& name, int depth,
                   std::uint64_t field_at) {
    const std::string what = "a symbol-table node of " + name;
    const std::uint64_t at = locate(address, kSymbolNodeBytes, what, field_at);
    const Block node = read(at, kSymbolNodeBytes);
    if (node.bytes.compare(0, 4, "SNOD") != 0 || get(node, 4, 1, what) != 1)
      damaged(what + " has no SNOD signature of version 1", at);
    claim(at, kSymbolNodeBytes, what);
    const std::uint64_t symbols = get(node, 6, 2, what);
    if (symbols > 2 * kGroupLeafK) damaged(what + " holds more entries than a node can", at + 6);
    for (std::uint64_t i = 0; i < symbols; ++i) {
      const std::uint64_t entry = 8 + 40 * i;
      const std::string child = heap_name(heap, get(node, entry, 8, what), at + entry);
      if (child.empty() || child.find('/') != std::string::npos || child == "." || child == "..")
        damaged("a link name '" + child + "' in " + name, at + entry);
      const std::string path = (name == "/" ? "/" : name + "/") + child;
      const std::uint64_t cache = get(node, entry + 16, 4, what);
      if (cache > 1) damaged("the entry of " + path + " is not a hard link", at + entry + 16);
      const SymbolTable cached{get(node, entry + 24, 8, what), get(node, entry + 32, 8, what)};
      object(get(node, entry + 8, 8, what), path, depth + 1, cache == 1 ? &cached : nullptr,
             at + entry + 8);
    }
  }

  // ---- datasets ----

  void dataset_object(const std::vector<Message>& messages, const std::string& name,
                      std::uint64_t at) {
    const Message* space = nullptr;
    const Message* type = nullptr;
    const Message* layout = nullptr;
    const Message* pipeline = nullptr;
    const Message* fill = nullptr;
    auto once = [&](const Message*& slot, const Message& m, const char* what) {
      if (slot) damaged(name + " has two " + what + " messages", m.data.at - 8);
      slot = &m;
    };
    for (const Message& m : messages) {
      switch (m.type) {
        case kDataspace:
          once(space, m, "dataspace");
          break;
        case kDatatype:
          once(type, m, "datatype");
          break;
        case kLayout:
          once(layout, m, "layout");
          break;
        case kFilterPipeline:
          once(pipeline, m, "filter pipeline");
          break;
        case kFillValue:
          once(fill, m, "fill value");
          break;
        default:
          common_message(m, name);
      }
    }
    if (!space || !type) damaged(name + " has no dataspace or no datatype", at);
    const Dataspace shape = dataspace(space->data, name);
    const Datatype value = datatype(type->data, name, false);
    if (shape.elements > file_bytes_ / value.size)
      damaged(name + " declares more values than the file could hold", space->data.at);
    if (fill) fill_value(fill->data, name, value);
    if (pipeline) filter_pipeline(pipeline->data, name);
    dataset_layout(layout->data, name, shape, value, pipeline != nullptr);
  }

  void dataset_layout(const Block& m, const std::string& name, const Dataspace& shape,
                      const Datatype& value, bool checksummed) {
    const std::string what = "the layout message of " + name;
    // Versions 1 and 2 lay the chunk dimensions out differently; HDF5 divided by the zeros it
    // read from a version-3 message relabelled 1.
    if (const auto version = get(m, 0, 1, what); version != 3)
      damaged(what + " has version " + std::to_string(version) + " (graspmap writes 3)", m.at);
    const std::uint64_t layout_class = get(m, 1, 1, what);
    const std::uint64_t bytes = shape.elements * value.size;
    if (layout_class == 1) {  // contiguous
      if (checksummed) damaged(name + " has a filter on contiguous storage", m.at + 1);
      const std::uint64_t address = get(m, 2, 8, what);
      const std::uint64_t size = get(m, 10, 8, what);
      if (size != bytes)
        damaged(name + " stores " + std::to_string(size) + " bytes for " + std::to_string(bytes),
                m.at + 10);
      if (address == kUndefined) return;  // nothing written: HDF5 reads fill values
      claim(locate(address, size, "the data of " + name, m.at + 2), size, "the data of " + name);
      return;
    }
    if (layout_class != 2)
      damaged(what + " has layout class " + std::to_string(layout_class) +
                  " (graspmap writes contiguous and chunked)",
              m.at + 1);
    if (!checksummed) damaged(name + " is chunked without its checksum", m.at + 1);
    const std::uint64_t rank = shape.dims.size();
    if (get(m, 2, 1, what) != rank + 1)
      damaged(what + " has chunks of another rank than the dataset", m.at + 2);
    if (rank == 0) damaged("scalar " + name + " is chunked", m.at + 2);
    std::vector<std::uint64_t> chunk(rank);
    std::uint64_t chunk_values = 1;
    for (std::uint64_t i = 0; i < rank; ++i) {
      chunk[i] = get(m, 11 + 4 * i, 4, what);
      if (chunk[i] == 0 || chunk[i] > shape.dims[i] || chunk[i] > kMaxChunkValues / chunk_values)
        damaged(what + " has a chunk dimension of " + std::to_string(chunk[i]) +
                    " for a dataset dimension of " + std::to_string(shape.dims[i]),
                m.at + 11 + 4 * i);
      chunk_values *= chunk[i];
    }
    if (get(m, 11 + 4 * rank, 4, what) != value.size)
      damaged(what + " has a value size other than its datatype's", m.at + 11 + 4 * rank);
    const std::uint64_t btree = get(m, 3, 8, what);
    if (btree != kUndefined)
      chunk_tree(btree, name, shape, chunk, chunk_values * value.size + kFletcher32Bytes, -1,
                 m.at + 3);
  }

  /// The chunk index (a v1 B-tree of type 1) at `address`: every chunk inside the file, where
  /// the dataset has one, of the size the writer stores.
  void chunk_tree(std::uint64_t address, const std::string& name, const Dataspace& shape,
                  const std::vector<std::uint64_t>& chunk, std::uint64_t chunk_bytes, int level,
                  std::uint64_t field_at) {
    const std::string what = "a chunk index node of " + name;
    const std::uint64_t rank = shape.dims.size();
    const std::uint64_t key = 8 + 8 * (rank + 1);
    const std::uint64_t bytes = 24 + (2 * kChunkIndexK + 1) * key + 2 * kChunkIndexK * 8;
    const std::uint64_t at = locate(address, bytes, what, field_at);
    const Block node = read(at, bytes);
    const int node_level = tree_node(node, 1, level, 2 * kChunkIndexK, what);
    claim(at, bytes, what);
    const std::uint64_t entries = get(node, 6, 2, what);
    for (std::uint64_t i = 0; i < entries; ++i) {
      const std::uint64_t k = 24 + i * (key + 8);
      const std::uint64_t child = get(node, k + key, 8, what);
      if (node_level > 0) {
        chunk_tree(child, name, shape, chunk, chunk_bytes, node_level - 1, at + k + key);
        continue;
      }
      if (get(node, k, 4, what) != chunk_bytes || get(node, k + 4, 4, what) != 0)
        damaged(what + " holds a chunk of another size or with a filter skipped", at + k);
      for (std::uint64_t d = 0; d <= rank; ++d) {
        const std::uint64_t offset = get(node, k + 8 + 8 * d, 8, what);
        if (d == rank ? offset != 0 : (offset % chunk[d] != 0 || offset >= shape.dims[d]))
          damaged(what + " holds a chunk at an offset outside the dataset", at + k + 8 + 8 * d);
      }
      claim(locate(child, chunk_bytes, "a chunk of " + name, at + k + key), chunk_bytes,
            "a chunk of " + name);
    }
  }

  void filter_pipeline(const Block& m, const std::string& name) {
    const std::string what = "the filter pipeline of " + name;
    if (get(m, 0, 1, what) != 1 || get(m, 1, 1, what) != 1)
      damaged(what + " is not one filter of version 1", m.at);
    if (get(m, 8, 2, what) != kFletcher32 || get(m, 14, 2, what) != 0)
      damaged(what + " holds a filter other than Fletcher-32", m.at + 8);
    if ((get(m, 12, 2, what) & ~1u) != 0) damaged(what + " has filter flags set", m.at + 12);
    const std::uint64_t name_bytes = get(m, 10, 2, what);
    if (16 + padded8(name_bytes) > m.size())
      damaged(what + "'s filter name overruns its message", m.at + 10);
    if (name_bytes > 0 && m.bytes.find('\0', 16) >= 16 + name_bytes)
      damaged(what + "'s filter name has no terminating NUL", m.at + 16);
  }

  void fill_value(const Block& m, const std::string& name, const Datatype& value) {
    const std::string what = "the fill value message of " + name;
    if (get(m, 0, 1, what) != 2)
      damaged(what + " has version " + std::to_string(get(m, 0, 1, what)) + " (graspmap writes 2)",
              m.at);
    if (get(m, 1, 1, what) < 1 || get(m, 1, 1, what) > 3 || get(m, 2, 1, what) > 2 ||
        get(m, 3, 1, what) > 1)
      damaged(what + " has an unknown allocation time, fill time or state", m.at + 1);
    if (get(m, 3, 1, what) == 1) {
      const std::uint64_t size = get(m, 4, 4, what);
      if ((size != 0 && size != value.size) || size > m.size() - 8)
        damaged(what + " holds a value of another size than the dataset's", m.at + 4);
    }
  }

  // ---- attributes, datatypes, dataspaces ----

  void attribute(const Message& m, const std::string& object, std::set<std::string>& names) {
    const Block& a = m.data;
    const std::string what = "an attribute message of " + object;
    if (get(a, 0, 1, what) != 1 || get(a, 1, 1, what) != 0)
      damaged(what + " is not of version 1", a.at);
    const std::uint64_t name_bytes = get(a, 2, 2, what);
    const std::uint64_t type_bytes = get(a, 4, 2, what);
    const std::uint64_t space_bytes = get(a, 6, 2, what);
    std::uint64_t p = 8;
    if (name_bytes < 2 || padded8(name_bytes) > a.size() - p)
      damaged(what + " has a name that overruns it", a.at + 2);
    const std::string name = a.bytes.substr(p, name_bytes);
    if (name.find('\0') != name_bytes - 1)
      damaged(what + " has a name without its terminating NUL", a.at + p);
    const std::string label = "attribute " + name.substr(0, name_bytes - 1) + " of " + object;
    if (!names.insert(name).second) damaged(label + " appears twice", a.at);
    p += padded8(name_bytes);
    if (padded8(type_bytes) > a.size() - p)
      damaged(label + "'s datatype overruns its message", a.at + 4);
    Block type{a.bytes.substr(p, type_bytes), a.at + p};
    const Datatype value = datatype(type, label, strings_ == Text::variable);
    p += padded8(type_bytes);
    if (padded8(space_bytes) > a.size() - p)
      damaged(label + "'s dataspace overruns its message", a.at + 6);
    const Dataspace shape = dataspace(Block{a.bytes.substr(p, space_bytes), a.at + p}, label);
    p += padded8(space_bytes);
    if (shape.elements > (a.size() - p) / value.size)
      damaged(label + "'s value overruns its message", a.at + p);
  }

  Datatype datatype(const Block& m, const std::string& name, bool variable_allowed,
                    bool nested = false) {
    const std::string what = "the datatype of " + name;
    const std::uint64_t head = get(m, 0, 1, what);
    const std::uint64_t bits = get(m, 1, 3, what);
    Datatype type{static_cast<int>(head & 15), get(m, 4, 4, what)};
    if (head >> 4 != 1) damaged(what + " is not of version 1", m.at);
    switch (type.type_class) {
      case 0:  // fixed-point: little-endian, zero padding, signed or not
        if ((bits & ~0x08u) != 0 ||
            (type.size != 1 && type.size != 2 && type.size != 4 && type.size != 8) ||
            get(m, 8, 2, what) != 0 || get(m, 10, 2, what) != 8 * type.size)
          damaged(what + " is not a little-endian integer of 1, 2, 4 or 8 bytes", m.at);
        return type;
      case 1: {  // IEEE 754 little-endian binary32 or binary64, exactly as HDF5 encodes them
        const bool is_double = type.size == 8;
        const std::uint64_t expected[] = {
            is_double ? 0x3f20u : 0x1f20u, 0, is_double ? 64u : 32u, is_double ? 52u : 23u,
            is_double ? 11u : 8u,          0, is_double ? 52u : 23u, is_double ? 1023u : 127u};
        const std::uint64_t found[] = {bits,
                                       get(m, 8, 2, what),
                                       get(m, 10, 2, what),
                                       get(m, 12, 1, what),
                                       get(m, 13, 1, what),
                                       get(m, 14, 1, what),
                                       get(m, 15, 1, what),
                                       get(m, 16, 4, what)};
        if ((type.size != 4 && !is_double) ||
            !std::equal(std::begin(found), std::end(found), std::begin(expected)))
          damaged(what + " is not a little-endian IEEE float of 4 or 8 bytes", m.at);
        return type;
      }
      case 3:  // fixed-length string: null-terminated, null- or space-padded; ASCII or UTF-8
        if ((bits & 0x0f) > 2 || (bits >> 4 & 0x0f) > 1 || (bits >> 8) != 0 || type.size == 0)
          damaged(what + " is not a fixed-length ASCII or UTF-8 string", m.at);
        return type;
      case 9: {  // variable-length string, in the global heap: legacy grasp maps only
        if (!variable_allowed || nested || (bits & 0x0f) != 1 || (bits >> 4 & 0x0f) > 2 ||
            (bits >> 8 & 0x0f) > 1 || (bits >> 12) != 0)
          damaged(what + " is variable-length (graspmap writes fixed-length strings)", m.at);
        const Datatype base = datatype(Block{m.bytes.substr(8), m.at + 8}, name, false, true);
        if (base.type_class != 0 || base.size != 1)
          damaged(what + " is a variable-length string of other than bytes", m.at + 8);
        type.size = 16;  // in the file: a global heap ID (length, collection address, index)
        return type;
      }
      default:
        damaged(what + " has class " + std::to_string(type.type_class) +
                    " (graspmap writes integers, floats and strings)",
                m.at);
    }
  }

  Dataspace dataspace(const Block& m, const std::string& name) {
    const std::string what = "the dataspace of " + name;
    if (get(m, 0, 1, what) != 1) damaged(what + " is not of version 1", m.at);
    const std::uint64_t rank = get(m, 1, 1, what);
    const std::uint64_t flags = get(m, 2, 1, what);
    if (rank > kMaxRank) damaged(what + " has rank " + std::to_string(rank), m.at + 1);
    if ((flags & ~1u) != 0) damaged(what + " has flags " + std::to_string(flags), m.at + 2);
    Dataspace space;
    for (std::uint64_t i = 0; i < rank; ++i) {
      const std::uint64_t dim = get(m, 8 + 8 * i, 8, what);
      if ((flags & 1) && get(m, 8 + 8 * (rank + i), 8, what) != dim)
        damaged(what + " has a maximum size other than its size", m.at + 8 + 8 * (rank + i));
      if (dim > file_bytes_ || (dim > 0 && space.elements > file_bytes_ / dim))
        damaged(what + " declares more values than the file could hold", m.at + 8 + 8 * i);
      space.dims.push_back(dim);
      space.elements *= dim;
    }
    return space;
  }

  std::string path_;
  Text strings_;
  std::uint64_t file_bytes_ = 0;
  std::ifstream in_;
  std::map<std::uint64_t, std::uint64_t> claimed_;  ///< start -> end of the structures seen
  SymbolTable root_stab_;
};

}  // namespace

void check_structure(const std::filesystem::path& path, Text strings) {
  Walk(path, strings).run();
}

}  // namespace graspmap::hdf5
