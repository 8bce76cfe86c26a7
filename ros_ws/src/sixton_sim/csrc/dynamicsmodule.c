/* sixton_sim._dynamics: Python binding of sixton_dynamics.c (buffers in, no copies). */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include "sixton_dynamics.h"

/* params arrive as a flat float64 array read as a sixton_params: the two must have one layout */
typedef char params_are_doubles[(sizeof(sixton_params) == SIXTON_N_PARAMS * sizeof(double)) ? 1 : -1];

static int get_doubles(PyObject *obj, Py_buffer *view, Py_ssize_t count, int writable, const char *name) {
    if (PyObject_GetBuffer(obj, view, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | (writable ? PyBUF_WRITABLE : 0)) < 0)
        return -1;
    if (view->format == NULL || view->format[0] != 'd' || view->format[1] != '\0' || view->itemsize != 8 ||
        view->len != count * 8) {
        PyErr_Format(PyExc_ValueError, "%s: need %zd contiguous float64 values", name, count);
        PyBuffer_Release(view);
        return -1;
    }
    return 0;
}

PyDoc_STRVAR(rk4_doc,
             "rk4_substeps(x, params, substeps, h, speed_cmd_rps, wind_mps, on_ground) -> on_ground\n\n"
             "x: float64[19], advanced in place; params: float64[33] (sixton_params field order);\n"
             "speed_cmd_rps: float64[substeps * 6]; wind_mps: float64[substeps * 9] (east, north, up [m/s]\n"
             "at the start, middle and end of each substep); h [s]. Returns whether the vehicle is on the ground.");

static PyObject *rk4_substeps(PyObject *self, PyObject *args) {
    PyObject *x_obj, *p_obj, *cmd_obj, *wind_obj;
    int substeps, on_ground;
    double h;
    Py_buffer x, p, cmd, wind;
    (void)self;
    if (!PyArg_ParseTuple(args, "OOidOOp", &x_obj, &p_obj, &substeps, &h, &cmd_obj, &wind_obj, &on_ground))
        return NULL;
    if (substeps < 1 || !(h > 0)) {
        PyErr_SetString(PyExc_ValueError, "need substeps >= 1 and h > 0");
        return NULL;
    }
    if (get_doubles(x_obj, &x, SIXTON_N_STATE, 1, "x") < 0) return NULL;
    if (get_doubles(p_obj, &p, SIXTON_N_PARAMS, 0, "params") < 0) goto release_x;
    if (get_doubles(cmd_obj, &cmd, (Py_ssize_t)substeps * SIXTON_N_ROTORS, 0, "speed_cmd_rps") < 0) goto release_p;
    if (get_doubles(wind_obj, &wind, (Py_ssize_t)substeps * 9, 0, "wind_mps") < 0) goto release_cmd;
    sixton_rk4_substeps((const sixton_params *)p.buf, (double *)x.buf, substeps, h, (const double *)cmd.buf,
                        (const double *)wind.buf, &on_ground);
    PyBuffer_Release(&wind);
    PyBuffer_Release(&cmd);
    PyBuffer_Release(&p);
    PyBuffer_Release(&x);
    return PyBool_FromLong(on_ground);
release_cmd:
    PyBuffer_Release(&cmd);
release_p:
    PyBuffer_Release(&p);
release_x:
    PyBuffer_Release(&x);
    return NULL;
}

static PyMethodDef methods[] = {{"rk4_substeps", rk4_substeps, METH_VARARGS, rk4_doc}, {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_dynamics", "C twin of the Sixton's dynamics.", -1,
                                    methods, NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit__dynamics(void) {
    PyObject *m = PyModule_Create(&module);
    if (m != NULL && PyModule_AddIntConstant(m, "N_PARAMS", SIXTON_N_PARAMS) < 0) {
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
