#include "gltf/decode_gltf_accessor.h"

#include <algorithm>
#include <cstring>

#include "gltf/tiny_gltf_ns.h"

namespace st {
namespace {

namespace tg = st_tinygltf;

int ComponentSize(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

int Components(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
      return 4;
    case TINYGLTF_TYPE_MAT2:
      return 4;
    case TINYGLTF_TYPE_MAT3:
      return 9;
    case TINYGLTF_TYPE_MAT4:
      return 16;
    default:
      return 0;
  }
}

// One component at p (little-endian, as glTF stores), as float.
float ReadComponent(const std::uint8_t* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      std::int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(v / 127.f, -1.f) : float(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      std::uint8_t v = *p;
      return normalized ? v / 255.f : float(v);
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.f, -1.f) : float(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.f : float(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return float(v);
    }
    default: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
}

std::string Acc(int i) { return "accessors[" + std::to_string(i) + "]"; }

// The bytes of bufferView `view` (checked against its buffer), or an error.
Result<std::pair<const std::uint8_t*, std::uint64_t>> ViewBytes(const tg::Model& m, int view,
                                                                 const std::string& what) {
  if (view < 0 || view >= static_cast<int>(m.bufferViews.size()))
    return InvalidInput(what + ": bufferView " + std::to_string(view) + " does not exist (" +
                        std::to_string(m.bufferViews.size()) + " defined)");
  const tg::BufferView& bv = m.bufferViews[view];
  const std::string w = "bufferViews[" + std::to_string(view) + "]";
  if (bv.buffer < 0 || bv.buffer >= static_cast<int>(m.buffers.size()))
    return InvalidInput(w + ": buffer " + std::to_string(bv.buffer) + " does not exist");
  const std::uint64_t size = m.buffers[bv.buffer].data.size();
  if (bv.byteOffset > size || bv.byteLength > size - bv.byteOffset)
    return InvalidInput(w + ": bytes " + std::to_string(bv.byteOffset) + ".." +
                        std::to_string(std::uint64_t(bv.byteOffset) + bv.byteLength) +
                        " lie outside buffers[" + std::to_string(bv.buffer) + "] (" +
                        std::to_string(size) + " bytes): the file is truncated or its counts lie");
  return std::make_pair(m.buffers[bv.buffer].data.data() + bv.byteOffset,
                        std::uint64_t(bv.byteLength));
}

}  // namespace

Result<GltfAttribute> DecodeGltfAccessor(const tg::Model& m, int index, const std::string& what,
                                         std::uint64_t max_count) {
  if (index < 0 || index >= static_cast<int>(m.accessors.size()))
    return InvalidInput(what + ": accessor " + std::to_string(index) + " does not exist (" +
                        std::to_string(m.accessors.size()) + " defined)");
  const tg::Accessor& a = m.accessors[index];
  const std::string w = Acc(index) + " (" + what + ")";
  const int csize = ComponentSize(a.componentType);
  const int comps = Components(a.type);
  if (csize == 0)
    return InvalidInput(w + ": componentType " + std::to_string(a.componentType) +
                        " is not a glTF 2.0 component type");
  if (comps == 0) return InvalidInput(w + ": type is not a glTF 2.0 accessor type");
  if (a.count > max_count)
    return InvalidInput(w + ": count " + std::to_string(a.count) + " is above the reader's budget " +
                        std::to_string(max_count) + " (--max-triangles)");
  const std::uint64_t elem = std::uint64_t(csize) * comps;
  GltfAttribute out;
  out.components = comps;
  out.accessor = index;
  if (a.bufferView >= 0) {
    Result<std::pair<const std::uint8_t*, std::uint64_t>> v = ViewBytes(m, a.bufferView, w);
    if (!v.ok()) return v.status();
    const std::uint64_t stride_given = m.bufferViews[a.bufferView].byteStride;
    const std::uint64_t stride = stride_given ? stride_given : elem;
    if (stride < elem)
      return InvalidInput(w + ": bufferView byteStride " + std::to_string(stride) +
                          " is smaller than one element (" + std::to_string(elem) + " bytes)");
    const std::uint64_t need = a.count == 0 ? 0 : a.byteOffset + stride * (a.count - 1) + elem;
    if (a.byteOffset > v->second || need > v->second)
      return InvalidInput(w + ": " + std::to_string(a.count) + " elements from byte " +
                          std::to_string(a.byteOffset) + " need " + std::to_string(need) +
                          " bytes but bufferViews[" + std::to_string(a.bufferView) + "] has " +
                          std::to_string(v->second) + ": the count lies or the file is truncated");
    out.values.resize(a.count * comps);
    const std::uint8_t* base = v->first + a.byteOffset;
    for (std::size_t i = 0; i < a.count; ++i)
      for (int c = 0; c < comps; ++c)
        out.values[i * comps + c] =
            ReadComponent(base + i * stride + std::size_t(c) * csize, a.componentType, a.normalized);
  } else {
    out.values.assign(a.count * comps, 0.f);  // no bufferView: zeros (sparse may fill)
  }
  if (a.sparse.isSparse) {
    const auto& sp = a.sparse;
    if (sp.count < 1 || std::uint64_t(sp.count) > a.count)
      return InvalidInput(w + ": sparse count " + std::to_string(sp.count) +
                          " must be between 1 and the accessor count " + std::to_string(a.count));
    const int isize = ComponentSize(sp.indices.componentType);
    if (isize == 0 || sp.indices.componentType == TINYGLTF_COMPONENT_TYPE_BYTE ||
        sp.indices.componentType == TINYGLTF_COMPONENT_TYPE_SHORT ||
        sp.indices.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT)
      return InvalidInput(w + ": sparse indices must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
    Result<std::pair<const std::uint8_t*, std::uint64_t>> iv =
        ViewBytes(m, sp.indices.bufferView, w + " sparse indices");
    if (!iv.ok()) return iv.status();
    Result<std::pair<const std::uint8_t*, std::uint64_t>> vv =
        ViewBytes(m, sp.values.bufferView, w + " sparse values");
    if (!vv.ok()) return vv.status();
    const std::uint64_t ioff = std::uint64_t(std::max(0, sp.indices.byteOffset));
    const std::uint64_t voff = std::uint64_t(std::max(0, sp.values.byteOffset));
    if (ioff > iv->second || std::uint64_t(sp.count) * isize > iv->second - ioff ||
        voff > vv->second || std::uint64_t(sp.count) * elem > vv->second - voff)
      return InvalidInput(w + ": sparse indices or values of " + std::to_string(sp.count) +
                          " elements lie outside their bufferViews");
    for (int k = 0; k < sp.count; ++k) {
      const std::uint64_t target = static_cast<std::uint64_t>(
          ReadComponent(iv->first + ioff + std::uint64_t(k) * isize, sp.indices.componentType, false));
      if (target >= a.count)
        return InvalidInput(w + ": sparse index " + std::to_string(target) +
                            " is out of range (count " + std::to_string(a.count) + ")");
      for (int c = 0; c < comps; ++c)
        out.values[target * comps + c] = ReadComponent(
            vv->first + voff + std::uint64_t(k) * elem + std::uint64_t(c) * csize,
            a.componentType, a.normalized);
    }
  }
  return out;
}

Result<std::vector<std::uint32_t>> DecodeGltfIndices(const tg::Model& m, int index,
                                                     std::size_t vertex_count,
                                                     const std::string& what,
                                                     std::uint64_t max_count) {
  if (index >= 0 && index < static_cast<int>(m.accessors.size())) {
    const tg::Accessor& a = m.accessors[index];
    if (a.type != TINYGLTF_TYPE_SCALAR ||
        (a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
         a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
         a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) ||
        a.normalized)
      return InvalidInput(Acc(index) + " (" + what +
                          "): indices must be SCALAR UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
  }
  Result<GltfAttribute> d = DecodeGltfAccessor(m, index, what, max_count);
  if (!d.ok()) return d.status();
  std::vector<std::uint32_t> out(d->values.size());
  const tg::Accessor& a = m.accessors[index];
  // float holds integers exactly only up to 2^24: UNSIGNED_INT indices are read again as
  // integers (the ranges were checked by the decode above).
  const bool reread = a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT &&
                      a.bufferView >= 0 && !a.sparse.isSparse;
  const std::uint8_t* raw = nullptr;
  std::size_t stride = 4;
  if (reread) {
    const tg::BufferView& bv = m.bufferViews[a.bufferView];
    raw = m.buffers[bv.buffer].data.data() + bv.byteOffset + a.byteOffset;
    if (bv.byteStride) stride = bv.byteStride;
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    std::uint64_t v = static_cast<std::uint64_t>(d->values[i]);
    if (reread) {
      std::uint32_t u;
      std::memcpy(&u, raw + i * stride, 4);
      v = u;
    }
    if (v >= vertex_count)
      return InvalidInput(Acc(index) + " (" + what + "): index " + std::to_string(i) + " is " +
                          std::to_string(v) + " but the primitive has " +
                          std::to_string(vertex_count) +
                          " vertices: the file is corrupt; re-export it");
    out[i] = static_cast<std::uint32_t>(v);
  }
  return out;
}

}  // namespace st
