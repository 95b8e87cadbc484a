"""d3dmc decoder for Python, over the library's C API (libd3dmc.so) with ctypes.

    import d3dmc
    with d3dmc.Decoder("anim.d3dmc") as decoder:
        print(decoder.info)                 # lattice origin and step, frame count, time scale
        for frame in decoder:               # frames pulled one at a time
            frame.positions                 # numpy float32 array (vertices, 3), when numpy is there
            frame.lattice, frame.faces      # int32 and uint32 arrays (vertices, 3) and (faces, 3)

Bytes that arrive in pieces decode with a PushDecoder; an Encoder codes frame by frame:

    decoder = d3dmc.PushDecoder()
    for chunk in chunks:
        for frame in decoder.feed(chunk):   # the frames the bytes so far complete
            ...
    for frame in decoder.end():             # the rest, once the stream has ended

    encoder = d3dmc.Encoder(lambda_=2e-5)   # settings of d3dmc_encoder_settings, by name
    encoder.begin(frame_count, box_min, box_max)
    for positions in frames:                # (vertices, 3) floats each
        out.write(encoder.add_frame(positions, triangles))   # the units completed so far
    out.write(encoder.finish())

Without numpy the arrays are lists of 3-tuples. The library is looked for in D3DMC_LIBRARY,
then beside this file's install prefix, then where the system finds libraries.
"""
import ctypes
import ctypes.util
import os

try:
    import numpy
except ImportError:  # the lists of tuples instead
    numpy = None

__all__ = ["Decoder", "PushDecoder", "Encoder", "Frame", "Error", "library_version"]


class Error(Exception):
    """A stream that does not decode, or a file that cannot be read: what and where."""


class _StreamInfo(ctypes.Structure):
    _fields_ = [("version_major", ctypes.c_int), ("version_minor", ctypes.c_int),
                ("frame_count", ctypes.c_uint32), ("position_bits", ctypes.c_int),
                ("lattice_origin", ctypes.c_double * 3), ("lattice_step", ctypes.c_double),
                ("time_scale", ctypes.c_uint32),
                ("spatial_prediction", ctypes.c_int), ("temporal_prediction", ctypes.c_int),
                ("mesh_lattice", ctypes.c_int), ("residual_contexts", ctypes.c_int),
                ("residual_prediction", ctypes.c_int), ("affine_prediction", ctypes.c_int)]


class _Frame(ctypes.Structure):
    _fields_ = [("index", ctypes.c_uint32), ("time", ctypes.c_uint32), ("intra", ctypes.c_int),
                ("vertex_count", ctypes.c_uint32), ("face_count", ctypes.c_uint32),
                ("lattice", ctypes.POINTER(ctypes.c_int32)), ("faces", ctypes.POINTER(ctypes.c_uint32)),
                ("hash_checked", ctypes.c_int)]


class _EncoderSettings(ctypes.Structure):
    _fields_ = [("mode", ctypes.c_char_p), ("tools", ctypes.c_char_p), ("lambda_", ctypes.c_double),
                ("position_bits", ctypes.c_int), ("motion_bits", ctypes.c_int), ("gom_length", ctypes.c_int),
                ("intra_switch", ctypes.c_int), ("preserve_order", ctypes.c_int), ("time_scale", ctypes.c_uint32),
                ("frame_hash", ctypes.c_int), ("threads", ctypes.c_int)]


def _load():
    candidates = []
    if os.environ.get("D3DMC_LIBRARY"):
        candidates.append(os.environ["D3DMC_LIBRARY"])
    here = os.path.dirname(os.path.abspath(__file__))
    for up in ("../../..", "../..", ".."):
        candidates.append(os.path.normpath(os.path.join(here, up, "lib", "libd3dmc.so.1")))
    found = ctypes.util.find_library("d3dmc")
    if found:
        candidates.append(found)
    for candidate in candidates:
        if os.path.exists(candidate) or candidate == found:
            lib = ctypes.CDLL(candidate)
            break
    else:
        raise ImportError("libd3dmc.so not found: set D3DMC_LIBRARY to its path")
    lib.d3dmc_version.restype = ctypes.c_char_p
    lib.d3dmc_last_error.restype = ctypes.c_char_p
    lib.d3dmc_decoder_open_file.argtypes = [ctypes.c_char_p, ctypes.POINTER(ctypes.c_void_p)]
    lib.d3dmc_decoder_open_memory.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.POINTER(ctypes.c_void_p)]
    lib.d3dmc_decoder_info.restype = ctypes.POINTER(_StreamInfo)
    lib.d3dmc_decoder_info.argtypes = [ctypes.c_void_p]
    lib.d3dmc_decoder_next.argtypes = [ctypes.c_void_p, ctypes.POINTER(_Frame)]
    lib.d3dmc_frame_positions.argtypes = [ctypes.c_void_p, ctypes.POINTER(_Frame), ctypes.POINTER(ctypes.c_float)]
    lib.d3dmc_decoder_close.argtypes = [ctypes.c_void_p]
    lib.d3dmc_decoder_open_push.argtypes = [ctypes.POINTER(ctypes.c_void_p)]
    lib.d3dmc_decoder_feed.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t]
    lib.d3dmc_decoder_feed_end.argtypes = [ctypes.c_void_p]
    lib.d3dmc_encoder_default_settings.argtypes = [ctypes.POINTER(_EncoderSettings)]
    lib.d3dmc_encoder_create.argtypes = [ctypes.POINTER(_EncoderSettings), ctypes.POINTER(ctypes.c_void_p)]
    lib.d3dmc_encoder_begin.argtypes = [ctypes.c_void_p, ctypes.c_uint32, ctypes.POINTER(ctypes.c_double),
                                        ctypes.POINTER(ctypes.c_double)]
    lib.d3dmc_encoder_add_frame_double.argtypes = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_double), ctypes.c_uint32,
                                                   ctypes.POINTER(ctypes.c_uint32), ctypes.c_uint32]
    out = [ctypes.c_void_p, ctypes.POINTER(ctypes.POINTER(ctypes.c_uint8)), ctypes.POINTER(ctypes.c_size_t)]
    lib.d3dmc_encoder_output.argtypes = out
    lib.d3dmc_encoder_finish.argtypes = out
    lib.d3dmc_encoder_close.argtypes = [ctypes.c_void_p]
    return lib


_lib = _load()


def library_version():
    return _lib.d3dmc_version().decode()


def _rows(pointer, rows, kind):
    """rows x 3 values from a C array, copied (the library reuses its buffers)."""
    if rows == 0:
        return numpy.zeros((0, 3), dtype=kind) if numpy is not None else []
    if numpy is not None:
        return numpy.ctypeslib.as_array(pointer, shape=(rows, 3)).astype(kind, copy=True)
    flat = pointer[:3 * rows]
    return [tuple(flat[3 * i:3 * i + 3]) for i in range(rows)]


class Frame:
    """One decoded frame: index, time (ticks), intra (starts a GOM), lattice, faces, positions."""

    def __init__(self, index, time, intra, hash_checked, lattice, faces, positions):
        self.index, self.time, self.intra, self.hash_checked = index, time, intra, hash_checked
        self.lattice, self.faces, self.positions = lattice, faces, positions


def _error():
    return Error(_lib.d3dmc_last_error().decode(errors="replace"))


class _Handle:
    """A handle of the C API, closed by close( ), at the end of a with block or when collected;
    _closer names the C function that closes it."""

    _closer = None

    def close(self):
        if getattr(self, "_handle", None):
            getattr(_lib, self._closer)(self._handle)
            self._handle = ctypes.c_void_p()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        self.close()


class Decoder(_Handle):
    """Opens a stream (a path, "-" for standard input, or bytes) and reads its header."""

    _closer = "d3dmc_decoder_close"

    def __init__(self, source):
        self._handle = ctypes.c_void_p()
        if isinstance(source, (bytes, bytearray)):
            self._data = ctypes.create_string_buffer(bytes(source), len(source))  # kept alive
            status = _lib.d3dmc_decoder_open_memory(self._data, len(source), ctypes.byref(self._handle))
        else:
            status = _lib.d3dmc_decoder_open_file(os.fsencode(source), ctypes.byref(self._handle))
        if status != 0:
            raise _error()
        self.info = _info(self._handle)

    def __iter__(self):
        return self

    def __next__(self):
        if not self._handle:
            raise StopIteration
        frame = _Frame()
        status = _lib.d3dmc_decoder_next(self._handle, ctypes.byref(frame))
        if status == 0:
            raise StopIteration
        if status < 0:
            raise _error()
        return _frame(self._handle, frame)


def _info(handle):
    raw = _lib.d3dmc_decoder_info(handle)
    if not raw:
        return None
    raw = raw.contents
    return {name: (list(getattr(raw, name)) if name == "lattice_origin" else getattr(raw, name))
            for name, _ in _StreamInfo._fields_}


def _frame(handle, frame):
    n = frame.vertex_count
    xyz = (ctypes.c_float * (3 * n))()
    _lib.d3dmc_frame_positions(handle, ctypes.byref(frame), xyz)
    positions = _rows(ctypes.cast(xyz, ctypes.POINTER(ctypes.c_float)), n, numpy.float32 if numpy is not None else float)
    return Frame(frame.index, frame.time, bool(frame.intra), bool(frame.hash_checked),
                 _rows(frame.lattice, n, numpy.int32 if numpy is not None else int),
                 _rows(frame.faces, frame.face_count, numpy.uint32 if numpy is not None else int), positions)


class PushDecoder(_Handle):
    """A decoder fed bytes as they arrive: feed( ) and end( ) give the frames they complete."""

    _closer = "d3dmc_decoder_close"

    def __init__(self):
        self._handle = ctypes.c_void_p()
        if _lib.d3dmc_decoder_open_push(ctypes.byref(self._handle)) != 0:
            raise _error()
        self.info = None  # the stream header's, once its bytes are fed

    def _frames(self):
        frames = []
        while True:
            frame = _Frame()
            status = _lib.d3dmc_decoder_next(self._handle, ctypes.byref(frame))
            if status < 0:
                raise _error()
            if self.info is None:
                self.info = _info(self._handle)
            if status != 1:  # D3DMC_NEED_DATA or D3DMC_END
                return frames
            frames.append(_frame(self._handle, frame))

    def feed(self, data):
        data = bytes(data)
        if _lib.d3dmc_decoder_feed(self._handle, data, len(data)) != 0:
            raise _error()
        return self._frames()

    def end(self):
        """After the last byte: the frames left; an error if the stream is incomplete."""
        if _lib.d3dmc_decoder_feed_end(self._handle) != 0:
            raise _error()
        return self._frames()


def _taken(data, size):
    return ctypes.string_at(data, size.value) if size.value else b""


class Encoder(_Handle):
    """Encodes frame by frame. Settings by name as in d3dmc_encoder_settings (lambda_ for lambda):
    mode, tools, lambda_, position_bits, motion_bits, gom_length, intra_switch, preserve_order,
    time_scale, frame_hash, threads."""

    _closer = "d3dmc_encoder_close"

    def __init__(self, **settings):
        self._handle = ctypes.c_void_p()
        s = _EncoderSettings()
        _lib.d3dmc_encoder_default_settings(ctypes.byref(s))
        self._keep = []
        for name, value in settings.items():
            if name not in dict(_EncoderSettings._fields_):
                raise TypeError("unknown encoder setting " + name)
            if isinstance(value, str):
                value = value.encode()
                self._keep.append(value)
            setattr(s, name, value)
        if _lib.d3dmc_encoder_create(ctypes.byref(s), ctypes.byref(self._handle)) != 0:
            raise _error()

    def begin(self, frame_count, box_min, box_max):
        """Before the first frame: how many frames, and a box that holds every vertex of them."""
        lo, hi = (ctypes.c_double * 3)(*box_min), (ctypes.c_double * 3)(*box_max)
        if _lib.d3dmc_encoder_begin(self._handle, frame_count, lo, hi) != 0:
            raise _error()

    def add_frame(self, positions, triangles):
        """positions: (vertices, 3) numbers; triangles: (faces, 3) vertex indices. Returns the
        stream bytes completed so far (after begin( ); b"" without it)."""
        flat = [float(v) for row in positions for v in row]
        tri = [int(v) for row in triangles for v in row]
        xyz = (ctypes.c_double * len(flat))(*flat)
        faces = (ctypes.c_uint32 * len(tri))(*tri)
        if _lib.d3dmc_encoder_add_frame_double(self._handle, xyz, len(flat) // 3, faces, len(tri) // 3) != 0:
            raise _error()
        data, size = ctypes.POINTER(ctypes.c_uint8)(), ctypes.c_size_t()
        if _lib.d3dmc_encoder_output(self._handle, ctypes.byref(data), ctypes.byref(size)) != 0:
            raise _error()
        return _taken(data, size)

    def finish(self):
        """Codes what is left and returns the bytes not yet returned."""
        data, size = ctypes.POINTER(ctypes.c_uint8)(), ctypes.c_size_t()
        if _lib.d3dmc_encoder_finish(self._handle, ctypes.byref(data), ctypes.byref(size)) != 0:
            raise _error()
        return _taken(data, size)
