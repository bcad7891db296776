/* protocol._framing: the C fast path of protocol/framing.py (read that module's docstring).
 *
 * FrameSplitter.feed(chunk) splits the stream at 0x00 delimiters, COBS-decodes each frame,
 * checks its CRC-16/CCITT-FALSE, its type and its payload length, and builds the packets:
 * the payload is unpacked by the message class's struct (`unpack_values`), regrouped into
 * arrays and texts as `GROUPS` says, and the message and packet tuples are allocated directly.
 * Each rejected frame calls on_drop(reason, detail), exactly as PyFrameSplitter does.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <structmember.h>
#include <string.h>

#define TYPE_COUNT 256
#define MIN_RAW_FRAME_BYTES 4
#define GROUP_TEXT 0

typedef struct {
    Py_ssize_t payload_bytes;   /* -1: no message with this type id */
    PyObject *unpack_values;    /* struct.Struct(...).unpack */
    PyTypeObject *message_type;
    Py_ssize_t field_count;
    Py_ssize_t *groups;         /* NULL: the struct values are the fields */
} Layout;

typedef struct {
    PyObject_HEAD
    Layout layouts[TYPE_COUNT];
    PyTypeObject *packet_type;
    PyObject *on_drop;          /* on_drop(reason, detail) for each rejected frame */
    Py_ssize_t max_encoded_bytes;
    unsigned char *pending;
    Py_ssize_t pending_length;
    int discarding;
    unsigned long long bytes_in;
    unsigned long long frames_ok;
    unsigned long long bytes_dropped;
} FrameSplitter;

static unsigned short crc_table[256];

static void build_crc_table(void)
{
    for (int byte = 0; byte < 256; byte++) {
        unsigned short crc = (unsigned short)(byte << 8);
        for (int bit = 0; bit < 8; bit++)
            crc = (unsigned short)((crc & 0x8000) ? (crc << 1) ^ 0x1021 : crc << 1);
        crc_table[byte] = crc;
    }
}

static unsigned short crc16_ccitt_false(const unsigned char *data, Py_ssize_t length)
{
    unsigned short crc = 0xFFFF;
    for (Py_ssize_t i = 0; i < length; i++)
        crc = (unsigned short)((crc << 8) ^ crc_table[((crc >> 8) ^ data[i]) & 0xFF]);
    return crc;
}

/* COBS-decode `length` bytes without zeros into `out`; the decoded length, or -1 when a length
 * code points past the end (the same rule as the cobs package). */
static Py_ssize_t cobs_decode(const unsigned char *in, Py_ssize_t length, unsigned char *out)
{
    Py_ssize_t in_index = 0, out_length = 0;
    while (in_index < length) {
        unsigned int code = in[in_index++];
        if (code == 0)
            return -1;                            /* never here: the input is split at zeros */
        Py_ssize_t end = in_index + (Py_ssize_t)code - 1;
        if (end > length)
            return -1;
        memcpy(out + out_length, in + in_index, (size_t)(end - in_index));
        out_length += end - in_index;
        in_index = end;
        if (in_index < length && code < 0xFF)
            out[out_length++] = 0;
    }
    return out_length;
}

static int add_drop(FrameSplitter *self, const char *reason, const char *detail,
                    Py_ssize_t byte_count)
{
    self->bytes_dropped += (unsigned long long)byte_count;
    PyObject *result = PyObject_CallFunction(self->on_drop, "ss", reason, detail);
    if (result == NULL)
        return -1;
    Py_DECREF(result);
    return 0;
}

/* The message of a checked raw frame, a new reference. */
static PyObject *build_message(const Layout *layout, const unsigned char *payload)
{
    PyObject *payload_bytes = PyBytes_FromStringAndSize((const char *)payload,
                                                        layout->payload_bytes);
    if (payload_bytes == NULL)
        return NULL;
    PyObject *values = PyObject_CallOneArg(layout->unpack_values, payload_bytes);
    Py_DECREF(payload_bytes);
    if (values == NULL)
        return NULL;
    if (!PyTuple_Check(values)) {
        Py_DECREF(values);
        PyErr_SetString(PyExc_TypeError, "unpack_values must return a tuple");
        return NULL;
    }
    PyObject *message = layout->message_type->tp_alloc(layout->message_type,
                                                       layout->field_count);
    if (message == NULL) {
        Py_DECREF(values);
        return NULL;
    }
    if (layout->groups == NULL) {
        if (PyTuple_GET_SIZE(values) != layout->field_count) {
            PyErr_SetString(PyExc_ValueError, "unpack_values gave the wrong number of values");
            goto fail;
        }
        for (Py_ssize_t i = 0; i < layout->field_count; i++)
            PyTuple_SET_ITEM(message, i, Py_NewRef(PyTuple_GET_ITEM(values, i)));
    } else {
        Py_ssize_t value_index = 0, value_count = PyTuple_GET_SIZE(values);
        for (Py_ssize_t i = 0; i < layout->field_count; i++) {
            Py_ssize_t group = layout->groups[i];
            Py_ssize_t used = group == GROUP_TEXT ? 1 : group;
            PyObject *item;
            if (value_index + used > value_count) {
                PyErr_SetString(PyExc_ValueError, "GROUPS needs more values than unpacked");
                goto fail;
            }
            if (group == GROUP_TEXT) {
                PyObject *raw = PyTuple_GET_ITEM(values, value_index);
                if (!PyBytes_Check(raw)) {
                    PyErr_SetString(PyExc_TypeError, "a text field must unpack to bytes");
                    goto fail;
                }
                const char *text = PyBytes_AS_STRING(raw);
                const char *nul = memchr(text, 0, (size_t)PyBytes_GET_SIZE(raw));
                Py_ssize_t text_length = nul ? nul - text : PyBytes_GET_SIZE(raw);
                item = PyUnicode_DecodeUTF8(text, text_length, "replace");
            } else if (group == 1) {
                item = Py_NewRef(PyTuple_GET_ITEM(values, value_index));
            } else {
                item = PyTuple_GetSlice(values, value_index, value_index + group);
            }
            if (item == NULL)
                goto fail;
            PyTuple_SET_ITEM(message, i, item);
            value_index += used;
        }
    }
    Py_DECREF(values);
    return message;
fail:
    Py_DECREF(values);
    Py_DECREF(message);
    return NULL;
}

/* Check one frame's COBS bytes and append its packet to `packets`, or record the drop.
 * -1 only on a Python error (memory, a failing unpack). */
static int handle_frame(FrameSplitter *self, const unsigned char *encoded, Py_ssize_t length,
                        PyObject *packets)
{
    char detail[120];
    unsigned char raw[512];
    if (length > self->max_encoded_bytes) {
        snprintf(detail, sizeof detail, "frame of %zd bytes, more than %zd", length,
                 self->max_encoded_bytes);
        return add_drop(self, "oversize", detail, length + 1);
    }
    Py_ssize_t raw_length = cobs_decode(encoded, length, raw);
    if (raw_length < 0)
        return add_drop(self, "cobs", "a length code points past the end of the frame",
                        length + 1);
    if (raw_length < MIN_RAW_FRAME_BYTES) {
        snprintf(detail, sizeof detail, "%zd bytes decoded, at least %d needed", raw_length,
                 MIN_RAW_FRAME_BYTES);
        return add_drop(self, "too_short", detail, length + 1);
    }
    unsigned int received = raw[raw_length - 2] | (unsigned int)raw[raw_length - 1] << 8;
    unsigned int computed = crc16_ccitt_false(raw, raw_length - 2);
    if (received != computed) {
        snprintf(detail, sizeof detail, "received 0x%04x, computed 0x%04x", received, computed);
        return add_drop(self, "crc", detail, length + 1);
    }
    const Layout *layout = &self->layouts[raw[0]];
    if (layout->payload_bytes < 0) {
        snprintf(detail, sizeof detail, "type 0x%02x", raw[0]);
        return add_drop(self, "unknown_type", detail, length + 1);
    }
    if (raw_length - 4 != layout->payload_bytes) {
        snprintf(detail, sizeof detail, "type 0x%02x needs %zd payload bytes, got %zd", raw[0],
                 layout->payload_bytes, raw_length - 4);
        return add_drop(self, "bad_length", detail, length + 1);
    }
    PyObject *message = build_message(layout, raw + 2);
    if (message == NULL)
        return -1;
    PyObject *frame = PyBytes_FromStringAndSize((const char *)encoded, length);
    PyObject *packet = self->packet_type->tp_alloc(self->packet_type, 3);
    if (frame == NULL || packet == NULL) {
        Py_DECREF(message);
        Py_XDECREF(frame);
        Py_XDECREF(packet);
        return -1;
    }
    PyTuple_SET_ITEM(packet, 0, PyLong_FromLong(raw[1]));
    PyTuple_SET_ITEM(packet, 1, message);
    PyTuple_SET_ITEM(packet, 2, frame);
    int status = PyList_Append(packets, packet);
    Py_DECREF(packet);
    self->frames_ok += status == 0;
    return status;
}

static PyObject *FrameSplitter_feed(FrameSplitter *self, PyObject *arg)
{
    Py_buffer view;
    if (PyObject_GetBuffer(arg, &view, PyBUF_SIMPLE) < 0)
        return NULL;
    const unsigned char *data = view.buf, *end = data + view.len;
    self->bytes_in += (unsigned long long)view.len;
    PyObject *packets = PyList_New(0);
    if (packets == NULL)
        goto fail;
    while (data < end) {
        const unsigned char *zero = memchr(data, 0, (size_t)(end - data));
        Py_ssize_t run = (zero ? zero : end) - data;
        if (zero == NULL) {                       /* the rest waits for its delimiter */
            if (self->discarding) {
                self->bytes_dropped += (unsigned long long)run;
            } else if (self->pending_length + run > self->max_encoded_bytes) {
                char detail[120];
                Py_ssize_t size = self->pending_length + run;
                snprintf(detail, sizeof detail, "%zd bytes without a delimiter, more than %zd",
                         size, self->max_encoded_bytes);
                self->pending_length = 0;
                self->discarding = 1;
                if (add_drop(self, "oversize", detail, size) < 0)
                    goto fail;
            } else {
                memcpy(self->pending + self->pending_length, data, (size_t)run);
                self->pending_length += run;
            }
            break;
        }
        if (self->discarding) {
            self->bytes_dropped += (unsigned long long)run + 1;
            self->discarding = 0;
        } else if (self->pending_length) {
            Py_ssize_t size = self->pending_length + run;
            if (size > self->max_encoded_bytes) {
                /* too long for the buffer: report it as handle_frame would */
                char detail[120];
                snprintf(detail, sizeof detail, "frame of %zd bytes, more than %zd", size,
                         self->max_encoded_bytes);
                self->pending_length = 0;
                if (add_drop(self, "oversize", detail, size + 1) < 0)
                    goto fail;
            } else {
                memcpy(self->pending + self->pending_length, data, (size_t)run);
                self->pending_length = 0;
                if (handle_frame(self, self->pending, size, packets) < 0)
                    goto fail;
            }
        } else if (run) {
            if (handle_frame(self, data, run, packets) < 0)
                goto fail;
        }
        data = zero + 1;
    }
    PyBuffer_Release(&view);
    return packets;
fail:
    PyBuffer_Release(&view);
    Py_XDECREF(packets);
    return NULL;
}

static void clear_layouts(FrameSplitter *self)
{
    for (int i = 0; i < TYPE_COUNT; i++) {
        Layout *layout = &self->layouts[i];
        Py_CLEAR(layout->unpack_values);
        Py_CLEAR(layout->message_type);
        PyMem_Free(layout->groups);
        layout->groups = NULL;
        layout->payload_bytes = -1;
    }
}

static int load_layout(Layout *layout, PyObject *cls)
{
    PyObject *size = NULL, *groups = NULL;
    if (!PyType_Check(cls) || !PyType_IsSubtype((PyTypeObject *)cls, &PyTuple_Type)) {
        PyErr_SetString(PyExc_TypeError, "each message class must be a tuple subclass");
        return -1;
    }
    size = PyObject_GetAttrString(cls, "PAYLOAD_BYTES");
    layout->unpack_values = PyObject_GetAttrString(cls, "unpack_values");
    groups = PyObject_GetAttrString(cls, "GROUPS");
    PyObject *fields = PyObject_GetAttrString(cls, "_fields");
    if (size == NULL || layout->unpack_values == NULL || groups == NULL || fields == NULL)
        goto fail;
    layout->payload_bytes = PyLong_AsSsize_t(size);
    layout->field_count = PyObject_Length(fields);
    if (layout->payload_bytes < 0 || layout->payload_bytes > 255 || layout->field_count < 0) {
        if (!PyErr_Occurred())
            PyErr_SetString(PyExc_ValueError, "PAYLOAD_BYTES must be 0..255");
        goto fail;
    }
    if (groups != Py_None) {
        PyObject *sequence = PySequence_Fast(groups, "GROUPS must be None or a sequence");
        if (sequence == NULL)
            goto fail;
        if (PySequence_Fast_GET_SIZE(sequence) != layout->field_count) {
            Py_DECREF(sequence);
            PyErr_SetString(PyExc_ValueError, "GROUPS needs one entry per field");
            goto fail;
        }
        layout->groups = PyMem_Calloc((size_t)layout->field_count + 1, sizeof(Py_ssize_t));
        for (Py_ssize_t i = 0; layout->groups && i < layout->field_count; i++) {
            layout->groups[i] = PyLong_AsSsize_t(PySequence_Fast_GET_ITEM(sequence, i));
            if (layout->groups[i] < 0 && !PyErr_Occurred())
                PyErr_SetString(PyExc_ValueError, "GROUPS entries must be >= 0");
        }
        Py_DECREF(sequence);
        if (layout->groups == NULL) {
            PyErr_NoMemory();
            goto fail;
        }
        if (PyErr_Occurred())
            goto fail;
    }
    layout->message_type = (PyTypeObject *)Py_NewRef(cls);
    Py_DECREF(size);
    Py_DECREF(groups);
    Py_DECREF(fields);
    return 0;
fail:
    layout->payload_bytes = -1;
    Py_XDECREF(size);
    Py_XDECREF(groups);
    Py_XDECREF(fields);
    return -1;
}

static int FrameSplitter_init(FrameSplitter *self, PyObject *args, PyObject *kwargs)
{
    static char *keywords[] = {"classes", "packet_type", "max_encoded_bytes", "on_drop", NULL};
    PyObject *classes, *packet_type, *on_drop;
    Py_ssize_t max_encoded_bytes;
    if (!PyArg_ParseTupleAndKeywords(args, kwargs, "OOnO", keywords, &classes, &packet_type,
                                     &max_encoded_bytes, &on_drop))
        return -1;
    if (!PyCallable_Check(on_drop)) {
        PyErr_SetString(PyExc_TypeError, "on_drop must be callable");
        return -1;
    }
    if (max_encoded_bytes < 1 || max_encoded_bytes > 500) {
        PyErr_SetString(PyExc_ValueError, "max_encoded_bytes must be 1..500");
        return -1;
    }
    if (!PyType_Check(packet_type)
        || !PyType_IsSubtype((PyTypeObject *)packet_type, &PyTuple_Type)) {
        PyErr_SetString(PyExc_TypeError, "packet_type must be a tuple subclass");
        return -1;
    }
    PyObject *sequence = PySequence_Fast(classes, "classes must be a sequence");
    if (sequence == NULL)
        return -1;
    if (PySequence_Fast_GET_SIZE(sequence) != TYPE_COUNT) {
        Py_DECREF(sequence);
        PyErr_SetString(PyExc_ValueError, "classes needs 256 entries, one per type id");
        return -1;
    }
    clear_layouts(self);
    for (int i = 0; i < TYPE_COUNT; i++) {
        PyObject *cls = PySequence_Fast_GET_ITEM(sequence, i);
        if (cls != Py_None && load_layout(&self->layouts[i], cls) < 0) {
            Py_DECREF(sequence);
            clear_layouts(self);
            return -1;
        }
    }
    Py_DECREF(sequence);
    PyMem_Free(self->pending);
    self->pending = PyMem_Malloc((size_t)max_encoded_bytes + 1);
    if (self->pending == NULL) {
        PyErr_NoMemory();
        return -1;
    }
    Py_XSETREF(self->packet_type, (PyTypeObject *)Py_NewRef(packet_type));
    Py_XSETREF(self->on_drop, Py_NewRef(on_drop));
    self->max_encoded_bytes = max_encoded_bytes;
    self->pending_length = 0;
    self->discarding = 0;
    self->bytes_in = self->frames_ok = self->bytes_dropped = 0;
    return 0;
}

static PyObject *FrameSplitter_new(PyTypeObject *type, PyObject *args, PyObject *kwargs)
{
    (void)args;
    (void)kwargs;
    FrameSplitter *self = (FrameSplitter *)type->tp_alloc(type, 0);
    if (self != NULL)
        for (int i = 0; i < TYPE_COUNT; i++)
            self->layouts[i].payload_bytes = -1;
    return (PyObject *)self;
}

static int FrameSplitter_traverse(FrameSplitter *self, visitproc visit, void *arg)
{
    for (int i = 0; i < TYPE_COUNT; i++) {
        Py_VISIT(self->layouts[i].unpack_values);
        Py_VISIT(self->layouts[i].message_type);
    }
    Py_VISIT(self->packet_type);
    Py_VISIT(self->on_drop);
    return 0;
}

static int FrameSplitter_clear(FrameSplitter *self)
{
    clear_layouts(self);
    Py_CLEAR(self->packet_type);
    Py_CLEAR(self->on_drop);
    return 0;
}

static void FrameSplitter_dealloc(FrameSplitter *self)
{
    PyObject_GC_UnTrack(self);
    FrameSplitter_clear(self);
    PyMem_Free(self->pending);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

static PyMethodDef FrameSplitter_methods[] = {
    {"feed", (PyCFunction)FrameSplitter_feed, METH_O,
     "feed(chunk) -> list of packets completed by this chunk"},
    {NULL, NULL, 0, NULL},
};

static PyMemberDef FrameSplitter_members[] = {
    {"bytes_in", T_ULONGLONG, offsetof(FrameSplitter, bytes_in), READONLY, "bytes fed"},
    {"frames_ok", T_ULONGLONG, offsetof(FrameSplitter, frames_ok), READONLY,
     "frames decoded into packets"},
    {"bytes_dropped", T_ULONGLONG, offsetof(FrameSplitter, bytes_dropped), READONLY,
     "bytes that were not part of a good frame"},
    {"max_encoded_bytes", T_PYSSIZET, offsetof(FrameSplitter, max_encoded_bytes), READONLY,
     "the longest COBS frame accepted"},
    {NULL, 0, 0, 0, NULL},
};

static PyTypeObject FrameSplitterType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "protocol._framing.FrameSplitter",
    .tp_doc = "FrameSplitter(classes, packet_type, max_encoded_bytes, on_drop): "
              "see protocol/framing.py",
    .tp_basicsize = sizeof(FrameSplitter),
    .tp_flags = Py_TPFLAGS_DEFAULT | Py_TPFLAGS_HAVE_GC,
    .tp_new = FrameSplitter_new,
    .tp_init = (initproc)FrameSplitter_init,
    .tp_dealloc = (destructor)FrameSplitter_dealloc,
    .tp_traverse = (traverseproc)FrameSplitter_traverse,
    .tp_clear = (inquiry)FrameSplitter_clear,
    .tp_methods = FrameSplitter_methods,
    .tp_members = FrameSplitter_members,
};

static PyObject *framing_crc16(PyObject *module, PyObject *arg)
{
    (void)module;
    Py_buffer view;
    if (PyObject_GetBuffer(arg, &view, PyBUF_SIMPLE) < 0)
        return NULL;
    unsigned short crc = crc16_ccitt_false(view.buf, view.len);
    PyBuffer_Release(&view);
    return PyLong_FromLong(crc);
}

static PyMethodDef framing_methods[] = {
    {"crc16", framing_crc16, METH_O, "crc16(data) -> CRC-16/CCITT-FALSE of data"},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef framing_module = {
    PyModuleDef_HEAD_INIT,
    .m_name = "protocol._framing",
    .m_doc = "C fast path of protocol.framing: frame splitting, COBS, CRC, packet building.",
    .m_size = -1,
    .m_methods = framing_methods,
};

PyMODINIT_FUNC PyInit__framing(void)
{
    build_crc_table();
    if (PyType_Ready(&FrameSplitterType) < 0)
        return NULL;
    PyObject *module = PyModule_Create(&framing_module);
    if (module == NULL)
        return NULL;
    if (PyModule_AddObjectRef(module, "FrameSplitter", (PyObject *)&FrameSplitterType) < 0) {
        Py_DECREF(module);
        return NULL;
    }
    return module;
}
