// A small SPIR-V reader: one pass over the instruction stream collects names, decorations,
// types, constants and variables, then resolves the bindings and the push-constant block.
#include "heatnet/gpu/spirv_reflect.hpp"

#include <algorithm>
#include <map>
#include <unordered_map>

#include "heatnet/error.hpp"

namespace heatnet::gpu {

const char* binding_type_name(BindingType type) {
  switch (type) {
    case BindingType::StorageBuffer: return "storage buffer";
    case BindingType::UniformBuffer: return "uniform buffer";
    case BindingType::UniformTexel: return "uniform texel buffer";
    case BindingType::StorageTexel: return "storage texel buffer";
  }
  return "?";
}

namespace {

// SPIR-V opcodes, decorations and enums used here (from the SPIR-V specification).
enum : uint32_t {
  OpName = 5, OpMemberName = 6, OpEntryPoint = 15, OpExecutionMode = 16, OpTypeBool = 20,
  OpTypeInt = 21, OpTypeFloat = 22, OpTypeVector = 23, OpTypeMatrix = 24, OpTypeImage = 25,
  OpTypeSampledImage = 27, OpTypeArray = 28, OpTypeRuntimeArray = 29, OpTypeStruct = 30,
  OpTypePointer = 32, OpConstant = 43, OpConstantComposite = 44, OpSpecConstantTrue = 48,
  OpSpecConstantFalse = 49, OpSpecConstant = 50, OpSpecConstantComposite = 51, OpVariable = 59,
  OpDecorate = 71, OpMemberDecorate = 72, OpExecutionModeId = 331,
};
enum : uint32_t {
  DecSpecId = 1, DecBlock = 2, DecBufferBlock = 3, DecRowMajor = 4, DecArrayStride = 6,
  DecMatrixStride = 7, DecBuiltIn = 11, DecNonWritable = 24, DecNonReadable = 25,
  DecBinding = 33, DecDescriptorSet = 34, DecOffset = 35,
};
enum : uint32_t { SCUniformConstant = 0, SCUniform = 2, SCPushConstant = 9, SCStorageBuffer = 12 };
enum : uint32_t { ModeLocalSize = 17, ModeLocalSizeId = 38, BuiltInWorkgroupSize = 25, DimBuffer = 5 };

struct Type {
  uint32_t op = 0;
  std::vector<uint32_t> operands;  // the instruction's words after the result id
};

struct Decorations {
  bool block = false, buffer_block = false, non_writable = false, non_readable = false;
  uint32_t binding = UINT32_MAX, set = UINT32_MAX, spec_id = UINT32_MAX, builtin = UINT32_MAX;
  uint32_t array_stride = 0, matrix_stride = 0;
  std::map<uint32_t, uint32_t> member_offset;
  std::map<uint32_t, bool> member_non_writable, member_non_readable;
};

std::string read_string(std::span<const uint32_t> w) {
  std::string s;
  for (uint32_t word : w)
    for (int b = 0; b < 4; ++b) {
      char c = static_cast<char>((word >> (8 * b)) & 0xff);
      if (!c) return s;
      s += c;
    }
  return s;
}

class Reader {
 public:
  Reader(std::span<const uint32_t> words, const std::string& name) : name_(name) {
    if (words.size() < 5 || words[0] != 0x07230203u) fail("not SPIR-V (bad magic number)");
    size_t i = 5;
    while (i < words.size()) {
      uint32_t count = words[i] >> 16, op = words[i] & 0xffff;
      if (count == 0 || i + count > words.size()) fail("truncated instruction");
      parse(op, words.subspan(i + 1, count - 1));
      i += count;
    }
  }

  ShaderInterface resolve() {
    ShaderInterface out;
    for (const auto& [id, v] : variables_) {
      auto [storage, pointee] = v;
      const Decorations& d = decorations_[id];
      if (storage == SCPushConstant) {
        out.push_constant_bytes = type_size(pointee);
        continue;
      }
      if (storage != SCUniform && storage != SCStorageBuffer && storage != SCUniformConstant) continue;
      if (d.binding == UINT32_MAX) continue;
      if (d.set != 0 && d.set != UINT32_MAX)
        fail("binding '" + names_[id] + "' uses descriptor set " + std::to_string(d.set) +
             "; heatnet kernels use set 0 only");
      BindingInfo b;
      b.binding = d.binding;
      b.name = names_.count(id) ? names_[id] : std::string();
      uint32_t t = pointee;
      while (types_[t].op == OpTypeArray || types_[t].op == OpTypeRuntimeArray) t = types_[t].operands[0];
      const Type& type = types_[t];
      if (type.op == OpTypeStruct) {
        const Decorations& td = decorations_[t];
        bool storage_buffer = storage == SCStorageBuffer || td.buffer_block;
        b.type = storage_buffer ? BindingType::StorageBuffer : BindingType::UniformBuffer;
        if (b.name.empty() && names_.count(t)) b.name = names_[t];
        size_t members = type.operands.size();
        bool all_nw = members > 0, all_nr = members > 0;
        for (uint32_t m = 0; m < members; ++m) {
          all_nw &= td.member_non_writable.count(m) > 0;
          all_nr &= td.member_non_readable.count(m) > 0;
        }
        b.writes = storage_buffer && !(d.non_writable || all_nw);
        b.reads = !(d.non_readable || all_nr);
      } else if (type.op == OpTypeImage || type.op == OpTypeSampledImage) {
        const Type& image = type.op == OpTypeSampledImage ? types_[type.operands[0]] : type;
        // OpTypeImage operands: sampled type, dim, depth, arrayed, ms, sampled, format
        if (image.operands.size() < 6 || image.operands[1] != DimBuffer)
          fail("binding '" + b.name + "' is an image that is not a texel buffer");
        bool storage_image = image.operands[5] == 2;
        b.type = storage_image ? BindingType::StorageTexel : BindingType::UniformTexel;
        b.writes = storage_image && !d.non_writable;
        b.reads = !d.non_readable;
      } else {
        fail("binding '" + b.name + "' has a descriptor kind heatnet does not bind");
      }
      out.bindings.push_back(b);
    }
    std::sort(out.bindings.begin(), out.bindings.end(),
              [](auto& a, auto& b) { return a.binding < b.binding; });
    for (size_t i = 1; i < out.bindings.size(); ++i)
      if (out.bindings[i].binding == out.bindings[i - 1].binding)
        fail("two variables share binding " + std::to_string(out.bindings[i].binding));

    for (int a = 0; a < 3; ++a) {
      out.local_size[a] = local_size_[a];
      if (uint32_t id = local_size_ids_[a]) {
        out.local_size[a] = constants_[id];
        if (decorations_[id].spec_id != UINT32_MAX) out.local_size_id[a] = decorations_[id].spec_id;
      }
    }
    // A WorkgroupSize built-in overrides the execution mode; its parts may be spec constants.
    for (const auto& [id, d] : decorations_) {
      if (d.builtin != BuiltInWorkgroupSize) continue;
      auto it = composites_.find(id);
      if (it == composites_.end()) continue;
      for (int a = 0; a < 3 && a < static_cast<int>(it->second.size()); ++a) {
        uint32_t part = it->second[a];
        out.local_size[a] = constants_.count(part) ? constants_[part] : 1;
        if (decorations_[part].spec_id != UINT32_MAX) out.local_size_id[a] = decorations_[part].spec_id;
      }
    }
    for (const auto& [id, d] : decorations_)
      if (d.spec_id != UINT32_MAX) out.spec_constants.push_back({d.spec_id, constants_[id]});
    std::sort(out.spec_constants.begin(), out.spec_constants.end(),
              [](auto& a, auto& b) { return a.id < b.id; });
    return out;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw KernelMismatchError("shader '" + name_ + "': " + what);
  }

  void parse(uint32_t op, std::span<const uint32_t> w) {
    switch (op) {
      case OpName:
        names_[w[0]] = read_string(w.subspan(1));
        break;
      case OpExecutionMode:
        if (w.size() >= 5 && w[1] == ModeLocalSize)
          for (int a = 0; a < 3; ++a) local_size_[a] = w[2 + a];
        break;
      case OpExecutionModeId:
        if (w.size() >= 5 && w[1] == ModeLocalSizeId)  // ids resolve after the constants are read
          for (int a = 0; a < 3; ++a) local_size_ids_[a] = w[2 + a];
        break;
      case OpTypeBool: case OpTypeInt: case OpTypeFloat: case OpTypeVector: case OpTypeMatrix:
      case OpTypeImage: case OpTypeSampledImage: case OpTypeArray: case OpTypeRuntimeArray:
      case OpTypeStruct:
        types_[w[0]] = Type{op, std::vector<uint32_t>(w.begin() + 1, w.end())};
        break;
      case OpTypePointer:
        pointers_[w[0]] = {w[1], w[2]};
        break;
      case OpConstant: case OpSpecConstant:
        constants_[w[1]] = w.size() > 2 ? w[2] : 0;
        break;
      case OpSpecConstantTrue: constants_[w[1]] = 1; break;
      case OpSpecConstantFalse: constants_[w[1]] = 0; break;
      case OpConstantComposite: case OpSpecConstantComposite:
        composites_[w[1]] = std::vector<uint32_t>(w.begin() + 2, w.end());
        break;
      case OpVariable: {
        auto p = pointers_.find(w[0]);
        if (p != pointers_.end()) variables_[w[1]] = {w[2], p->second.second};
        break;
      }
      case OpDecorate: {
        Decorations& d = decorations_[w[0]];
        uint32_t value = w.size() > 2 ? w[2] : 0;
        switch (w[1]) {
          case DecBlock: d.block = true; break;
          case DecBufferBlock: d.buffer_block = true; break;
          case DecNonWritable: d.non_writable = true; break;
          case DecNonReadable: d.non_readable = true; break;
          case DecBinding: d.binding = value; break;
          case DecDescriptorSet: d.set = value; break;
          case DecSpecId: d.spec_id = value; break;
          case DecBuiltIn: d.builtin = value; break;
          case DecArrayStride: d.array_stride = value; break;
          default: break;
        }
        break;
      }
      case OpMemberDecorate: {
        Decorations& d = decorations_[w[0]];
        uint32_t member = w[1], value = w.size() > 3 ? w[3] : 0;
        if (w[2] == DecOffset) d.member_offset[member] = value;
        if (w[2] == DecNonWritable) d.member_non_writable[member] = true;
        if (w[2] == DecNonReadable) d.member_non_readable[member] = true;
        if (w[2] == DecMatrixStride) d.matrix_stride = value;
        break;
      }
      default:
        break;
    }
  }

  // Byte size of a type as laid out in a push-constant block (explicit offsets and strides).
  uint32_t type_size(uint32_t id) {
    const Type& t = types_[id];
    switch (t.op) {
      case OpTypeBool: return 4;
      case OpTypeInt: case OpTypeFloat: return t.operands[0] / 8;
      case OpTypeVector: return type_size(t.operands[0]) * t.operands[1];
      case OpTypeMatrix: {
        uint32_t stride = decorations_[id].matrix_stride;
        return t.operands[1] * (stride ? stride : type_size(t.operands[0]));
      }
      case OpTypeArray: {
        uint32_t stride = decorations_[id].array_stride;
        return constants_[t.operands[1]] * (stride ? stride : type_size(t.operands[0]));
      }
      case OpTypeStruct: {
        uint32_t end = 0;
        const Decorations& d = decorations_[id];
        for (uint32_t m = 0; m < t.operands.size(); ++m) {
          auto off = d.member_offset.find(m);
          uint32_t offset = off != d.member_offset.end() ? off->second : end;
          end = std::max(end, offset + type_size(t.operands[m]));
        }
        return end;
      }
      default:
        fail("push-constant block holds a type heatnet cannot size (opcode " + std::to_string(t.op) + ")");
    }
  }

  std::string name_;
  std::unordered_map<uint32_t, std::string> names_;
  std::unordered_map<uint32_t, Type> types_;
  std::unordered_map<uint32_t, std::pair<uint32_t, uint32_t>> pointers_;  // storage, pointee
  std::unordered_map<uint32_t, uint32_t> constants_;
  std::unordered_map<uint32_t, std::vector<uint32_t>> composites_;
  std::map<uint32_t, std::pair<uint32_t, uint32_t>> variables_;  // storage, pointee type
  std::map<uint32_t, Decorations> decorations_;
  uint32_t local_size_[3] = {1, 1, 1};
  uint32_t local_size_ids_[3] = {0, 0, 0};
};

}  // namespace

ShaderInterface reflect_spirv(std::span<const uint32_t> words, const std::string& name) {
  return Reader(words, name).resolve();
}

}  // namespace heatnet::gpu
