// The d3dmc module for Python (pybind11 over the library's C++ API, api/include/d3dmc/):
//
//   import d3dmc
//   with d3dmc.Decoder("anim.d3dmc") as decoder:
//       print(decoder.info)              # lattice origin and step, frame count, time scale, tools
//       for frame in decoder:            # frames pulled one at a time
//           frame.positions              # numpy float32 array (vertices, 3)
//           frame.lattice, frame.faces   # int32 (vertices, 3) and uint32 (faces, 3) arrays
//
// Bytes that arrive in pieces decode with a PushDecoder; an Encoder codes frame by frame:
//
//   decoder = d3dmc.PushDecoder()
//   for chunk in chunks:
//       for frame in decoder.feed(chunk):   # the frames the bytes so far complete
//           ...
//   for frame in decoder.end():             # the rest, once the stream has ended
//
//   encoder = d3dmc.Encoder(lambda_=2e-5)   # EncoderSettings by name (lambda_ for lambda)
//   encoder.begin(frame_count, box_min, box_max)
//   for positions in frames:                # (vertices, 3) numbers each
//       out.write(encoder.add_frame(positions, triangles))   # the units completed so far
//   out.write(encoder.finish())
//
// A stream that does not decode raises d3dmc.Error, whose kind is the specification's error
// class ("truncated", "crc_mismatch", ...) or "io", "settings", "input". The decoding and
// encoding calls release the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "d3dmc/decoder.h"
#include "d3dmc/encoder.h"

namespace py = pybind11;

namespace {

// One decoded frame, its arrays copied out of the decoder's (which it reuses).
struct PyFrame {
  uint32_t index = 0;
  uint32_t time = 0;
  bool intra = false;
  bool hash_checked = false;
  py::array_t<int32_t> lattice;
  py::array_t<uint32_t> faces;
  py::array_t<float> positions;
  py::object texcoords = py::none();         // (values, 2) float64 u, v, or None (version 1.8)
  py::object texcoord_corners = py::none();  // (faces, 3) uint32 indices into texcoords, or None
};

template <typename T, typename Row>
py::array_t<T> rows_array(const Row* rows, size_t count) {
  py::array_t<T> out({py::ssize_t(count), py::ssize_t(3)});
  if (count > 0) std::memcpy(out.mutable_data(), rows, count * 3 * sizeof(T));
  return out;
}

PyFrame to_python(const d3dmc::Frame& frame, const std::vector<float>& xyz) {
  PyFrame out;
  out.index = frame.index;
  out.time = frame.time;
  out.intra = frame.intra;
  out.hash_checked = frame.hash_checked;
  out.lattice = rows_array<int32_t>(frame.lattice.data(), frame.vertex_count());
  static const std::vector<std::array<uint32_t, 3>> kNoFaces;
  const auto& faces = frame.faces ? *frame.faces : kNoFaces;
  out.faces = rows_array<uint32_t>(faces.data(), faces.size());
  out.positions = rows_array<float>(xyz.data(), frame.vertex_count());
  if (frame.texcoords) {
    const auto& uv = frame.texcoords->uv;
    py::array_t<double> values({py::ssize_t(uv.size()), py::ssize_t(2)});
    if (!uv.empty()) std::memcpy(values.mutable_data(), uv.data(), uv.size() * 2 * sizeof(double));
    out.texcoords = values;
    out.texcoord_corners = rows_array<uint32_t>(frame.texcoords->corners.data(), frame.texcoords->corners.size());
  }
  return out;
}

py::dict info_dict(const d3dmc::StreamInfo& info) {
  py::dict d;
  d["version_major"] = info.version_major;
  d["version_minor"] = info.version_minor;
  d["frame_count"] = info.frame_count;
  d["position_bits"] = info.position_bits;
  d["lattice_origin"] = std::vector<double>(info.lattice_origin, info.lattice_origin + 3);
  d["lattice_step"] = info.lattice_step;
  d["time_scale"] = info.time_scale;
  d["spatial_prediction"] = int(info.spatial_prediction);
  d["temporal_prediction"] = int(info.temporal_prediction);
  d["mesh_lattice"] = int(info.mesh_lattice);
  d["residual_contexts"] = int(info.residual_contexts);
  d["residual_prediction"] = int(info.residual_prediction);
  d["affine_prediction"] = int(info.affine_prediction);
  d["affine_key_geometry"] = int(info.affine_key_geometry);
  d["texcoords"] = int(info.texcoords);
  return d;
}

// A stream opened from a path (or "-") or from bytes, which it keeps while it decodes.
class PyDecoder {
 public:
  explicit PyDecoder(const py::object& source) {
    if (py::isinstance<py::bytes>(source) || py::isinstance<py::bytearray>(source) ||
        py::isinstance<py::memoryview>(source)) {
      data_ = std::make_shared<std::string>(py::bytes(source).cast<std::string>());
      py::gil_scoped_release unlocked;
      decoder_.emplace(d3dmc::Decoder::open_memory(data_->data(), data_->size()));
    } else {
      const std::string path = py::str(py::module_::import("os").attr("fsdecode")(source)).cast<std::string>();
      py::gil_scoped_release unlocked;
      decoder_.emplace(d3dmc::Decoder::open_file(path));
    }
    info_ = info_dict(decoder_->info());
  }

  py::dict info() const { return info_; }

  PyFrame next() {
    if (!decoder_) throw py::stop_iteration();
    d3dmc::Frame frame;
    std::vector<float> xyz;
    bool more = false;
    {
      py::gil_scoped_release unlocked;
      more = decoder_->next(&frame);
      if (more) xyz = decoder_->positions_float(frame);
    }
    if (!more) {
      close();  // the stream ended and passed every check
      throw py::stop_iteration();
    }
    return to_python(frame, xyz);
  }

  void close() {
    decoder_.reset();
    data_.reset();
  }

 private:
  std::shared_ptr<std::string> data_;
  std::optional<d3dmc::Decoder> decoder_;
  py::dict info_;
};

class PyPushDecoder {
 public:
  PyPushDecoder() : decoder_(std::make_unique<d3dmc::PushDecoder>()) {}

  py::object info() const { return info_; }

  py::list feed(const py::bytes& data) {
    const std::string bytes = data;
    {
      py::gil_scoped_release unlocked;
      open().feed(bytes.data(), bytes.size());
    }
    return frames();
  }

  // After the last byte: the frames left; an Error if the stream is incomplete.
  py::list end() {
    {
      py::gil_scoped_release unlocked;
      open().end_of_input();
    }
    return frames();
  }

  void close() { decoder_.reset(); }

 private:
  d3dmc::PushDecoder& open() {
    if (!decoder_) throw d3dmc::Error("the push decoder is closed", "settings");
    return *decoder_;
  }

  py::list frames() {
    py::list out;
    while (true) {
      d3dmc::Frame frame;
      std::vector<float> xyz;
      d3dmc::PushDecoder::Status status;
      {
        py::gil_scoped_release unlocked;
        status = open().next(&frame);
        if (status == d3dmc::PushDecoder::Status::frame) xyz = decoder_->positions_float(frame);
      }
      if (info_.is_none() && decoder_->info()) info_ = info_dict(*decoder_->info());
      if (status != d3dmc::PushDecoder::Status::frame) return out;
      out.append(py::cast(to_python(frame, xyz)));
    }
  }

  std::unique_ptr<d3dmc::PushDecoder> decoder_;
  py::object info_ = py::none();
};

// (vertices, 3) numbers of any array-like, as doubles; (faces, 3) indices as 32-bit.
std::vector<double> positions_of(const py::object& positions) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(positions);
  if (!a || a.ndim() != 2 || a.shape(1) != 3) throw py::value_error("positions must be (vertices, 3) numbers");
  return std::vector<double>(a.data(), a.data() + a.size());
}

std::vector<uint32_t> triangles_of(const py::object& triangles) {
  const auto a = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(triangles);
  if (!a || (a.size() > 0 && (a.ndim() != 2 || a.shape(1) != 3)))
    throw py::value_error("triangles must be (faces, 3) vertex indices");
  std::vector<uint32_t> out(size_t(a.size()));
  for (py::ssize_t i = 0; i < a.size(); ++i) {
    const int64_t v = a.data()[i];
    if (v < 0 || v > int64_t(UINT32_MAX)) throw py::value_error("a triangle's vertex index " + std::to_string(v) + " is out of range");
    out[size_t(i)] = uint32_t(v);
  }
  return out;
}

py::bytes as_bytes(const std::vector<uint8_t>& data) {
  return py::bytes(reinterpret_cast<const char*>(data.data()), data.size());
}

class PyEncoder {
 public:
  explicit PyEncoder(const py::kwargs& settings) {
    d3dmc::EncoderSettings s;
    for (const auto& item : settings) {
      const std::string name = py::str(item.first);
      const py::handle value = item.second;
      if (name == "mode") s.mode = value.cast<std::string>();
      else if (name == "tools") s.tools = value.cast<std::string>();
      else if (name == "lambda_") s.lambda = value.cast<double>();
      else if (name == "position_bits") s.position_bits = value.cast<int>();
      else if (name == "motion_bits") s.motion_bits = value.cast<int>();
      else if (name == "gom_length") s.gom_length = value.cast<int>();
      else if (name == "intra_switch") s.intra_switch = value.cast<bool>();
      else if (name == "preserve_order") s.preserve_order = value.cast<bool>();
      else if (name == "time_scale") s.time_scale = value.cast<uint32_t>();
      else if (name == "frame_hash") s.frame_hash = value.cast<bool>();
      else if (name == "threads") s.threads = value.cast<int>();
      else throw py::type_error("unknown encoder setting " + name);
    }
    encoder_ = std::make_unique<d3dmc::Encoder>(s);
  }

  // Before the first frame: how many frames, and a box that holds every vertex of them.
  void begin(size_t frame_count, const std::vector<double>& box_min, const std::vector<double>& box_max) {
    if (box_min.size() != 3 || box_max.size() != 3) throw py::value_error("the box corners need 3 coordinates each");
    open().begin(frame_count, box_min.data(), box_max.data());
    begun_ = true;
  }

  // Returns the stream bytes completed so far (b"" before begin( ): the stream is made at finish( )).
  py::bytes add_frame(const py::object& positions, const py::object& triangles) {
    const std::vector<double> xyz = positions_of(positions);
    const std::vector<uint32_t> tri = triangles_of(triangles);
    std::vector<uint8_t> out;
    {
      py::gil_scoped_release unlocked;
      open().add_frame(xyz.data(), xyz.size() / 3, tri.data(), tri.size() / 3);
      if (begun_) out = encoder_->take_output();
    }
    return as_bytes(out);
  }

  // Codes what is left and returns the bytes not yet returned.
  py::bytes finish() {
    std::vector<uint8_t> out;
    {
      py::gil_scoped_release unlocked;
      out = open().finish();
    }
    return as_bytes(out);
  }

  void close() { encoder_.reset(); }

 private:
  d3dmc::Encoder& open() {
    if (!encoder_) throw d3dmc::Error("the encoder is closed", "settings");
    return *encoder_;
  }
  std::unique_ptr<d3dmc::Encoder> encoder_;
  bool begun_ = false;
};

template <typename T>
void context_manager(py::class_<T>& c) {
  c.def("close", &T::close, "Releases the decoder or encoder; it takes no more calls.");
  c.def("__enter__", [](py::object self) { return self; });
  c.def("__exit__", [](T& self, py::args) { self.close(); });
}

}  // namespace

PYBIND11_MODULE(d3dmc, m) {
  m.doc() = "d3dmc: decode and encode animated meshes of fixed connectivity (the d3dmc library's API)";
  static py::exception<d3dmc::Error> error(m, "Error");
  error.doc() = "A stream that does not decode, or a file that cannot be read: what and where (kind: the error class).";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const d3dmc::Error& e) {
      py::object instance = py::reinterpret_borrow<py::object>(error.ptr())(e.what());
      instance.attr("kind") = e.kind();
      PyErr_SetObject(error.ptr(), instance.ptr());
    }
  });

  py::class_<PyFrame>(m, "Frame", "One decoded frame: index, time (ticks), intra (starts a GOM), lattice, faces, positions.")
      .def_readonly("index", &PyFrame::index)
      .def_readonly("time", &PyFrame::time)
      .def_readonly("intra", &PyFrame::intra)
      .def_readonly("hash_checked", &PyFrame::hash_checked)
      .def_readonly("lattice", &PyFrame::lattice)
      .def_readonly("faces", &PyFrame::faces)
      .def_readonly("positions", &PyFrame::positions)
      .def_readonly("texcoords", &PyFrame::texcoords)
      .def_readonly("texcoord_corners", &PyFrame::texcoord_corners);

  py::class_<PyDecoder> decoder(m, "Decoder", "Opens a stream (a path, \"-\" for standard input, or bytes) and reads its header.");
  decoder.def(py::init<const py::object&>(), py::arg("source"))
      .def_property_readonly("info", &PyDecoder::info)
      .def("__iter__", [](py::object self) { return self; })
      .def("__next__", &PyDecoder::next);
  context_manager(decoder);

  py::class_<PyPushDecoder> push(m, "PushDecoder", "A decoder fed bytes as they arrive: feed( ) and end( ) give the frames they complete.");
  push.def(py::init<>())
      .def_property_readonly("info", &PyPushDecoder::info, "The stream header's, once its bytes are fed (else None).")
      .def("feed", &PyPushDecoder::feed, py::arg("data"))
      .def("end", &PyPushDecoder::end);
  context_manager(push);

  py::class_<PyEncoder> encoder(m, "Encoder",
                                "Encodes frame by frame. Settings by name: mode, tools, lambda_, position_bits, motion_bits, "
                                "gom_length, intra_switch, preserve_order, time_scale, frame_hash, threads.");
  encoder.def(py::init<const py::kwargs&>())
      .def("begin", &PyEncoder::begin, py::arg("frame_count"), py::arg("box_min"), py::arg("box_max"))
      .def("add_frame", &PyEncoder::add_frame, py::arg("positions"), py::arg("triangles"))
      .def("finish", &PyEncoder::finish);
  context_manager(encoder);

  m.def("library_version", [] { return std::string(d3dmc::library_version()); }, "The library's version, e.g. \"1.0.0\".");
}
