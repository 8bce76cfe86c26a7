/* CPython binding of the GPAD core, compiled once per precision from this one file:
 *   sixton_gpad._gpad_double (default)  and  sixton_gpad._gpad_float (-DGPAD_FLOAT).
 *
 * A Solver owns its workspace. Setup copies H and G (once); solve() takes c and b without a copy
 * (C-contiguous 1-D arrays of the build's dtype and the right length, else ValueError), releases
 * the GIL while it iterates, and returns a fresh copy of w plus a named info tuple.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

#include "gpad.h"

#ifdef GPAD_FLOAT
#define MODULE_NAME "_gpad_float"
#define MODULE_INIT PyInit__gpad_float
#define NPY_REAL NPY_FLOAT32
#define NPY_REAL_NAME "float32"
#else
#define MODULE_NAME "_gpad_double"
#define MODULE_INIT PyInit__gpad_double
#define NPY_REAL NPY_FLOAT64
#define NPY_REAL_NAME "float64"
#endif

static PyObject *InvalidInputError; /* subclass of ValueError */
static PyTypeObject InfoType;

/* SolveInfo's fields, by name: the index of each is its enum entry (one table, one order) */
enum info_field {
    INFO_STATUS, INFO_STATUS_TEXT, INFO_ITERATIONS, INFO_RESTARTS, INFO_EXACT_FINISH_STEPS, INFO_OBJECTIVE,
    INFO_MAX_VIOLATION, INFO_GAP, INFO_SOLVE_TIME, INFO_DUAL_NORM, INFO_FIELD_COUNT
};
static PyStructSequence_Field info_fields[INFO_FIELD_COUNT + 1] = {
    [INFO_STATUS] = {"status", "gpad status code (SOLVED, MAX_ITERATIONS, PRIMAL_INFEASIBLE, SOLVED_INACCURATE)"},
    [INFO_STATUS_TEXT] = {"status_text", "the status in words"},
    [INFO_ITERATIONS] = {"iterations", "iterations taken"},
    [INFO_RESTARTS] = {"restarts", "momentum restarts taken"},
    [INFO_EXACT_FINISH_STEPS] = {"exact_finish_steps", "working-row changes of the exact finish (exact_finish)"},
    [INFO_OBJECTIVE] = {"objective", "1/2 w'Hw + c'w at the returned w"},
    [INFO_MAX_VIOLATION] = {"max_violation", "max_i (G w - b)_i >= 0, original units"},
    [INFO_GAP] = {"gap", "certified V(w) - V* upper bound, -1 if not certified"},
    [INFO_SOLVE_TIME] = {"solve_time", "wall time of the C solve call [s]"},
    [INFO_DUAL_NORM] = {"dual_norm", "||y||_2 of the kept duals, scaled and merged (what dual_bound bounds)"},
    [INFO_FIELD_COUNT] = {NULL, NULL}};
static PyStructSequence_Desc info_desc = {"sixton_gpad.SolveInfo", "Outcome of one GPAD solve.",
                                          info_fields, INFO_FIELD_COUNT};

typedef struct {
    PyObject_HEAD
    gpad_solver *solver;
    void *workspace;
    gpad_int n, m;
    gpad_settings settings;
    int busy; /* a solve is running without the GIL: reject concurrent use of one solver */
} SolverObject;

/* ---- settings <-> keyword arguments ----------------------------------------------------- */
typedef enum { F_INT, F_REAL, F_FLAG } field_kind;
typedef struct {
    const char *name;
    field_kind kind;
    size_t offset;
} field_spec;
static const field_spec setting_fields[] = {
    {"max_iter", F_INT, offsetof(gpad_settings, max_iter)},
    {"eps_g", F_REAL, offsetof(gpad_settings, eps_g)},
    {"eps_v", F_REAL, offsetof(gpad_settings, eps_v)},
    {"warm_start", F_FLAG, offsetof(gpad_settings, warm_start)},
    {"scale_variables", F_FLAG, offsetof(gpad_settings, scale_variables)},
    {"scale_rows", F_FLAG, offsetof(gpad_settings, scale_rows)},
    {"remove_duplicates", F_FLAG, offsetof(gpad_settings, remove_duplicates)},
    {"jacobi", F_FLAG, offsetof(gpad_settings, jacobi)},
    {"adaptive_restart", F_FLAG, offsetof(gpad_settings, adaptive_restart)},
    {"infeasibility_check_every", F_INT, offsetof(gpad_settings, infeasibility_check_every)},
    {"eps_infeasible", F_REAL, offsetof(gpad_settings, eps_infeasible)},
    {"dual_bound", F_REAL, offsetof(gpad_settings, dual_bound)},
    {"exact_finish", F_FLAG, offsetof(gpad_settings, exact_finish)},
};
#define N_SETTINGS (sizeof setting_fields / sizeof setting_fields[0])

static PyObject *settings_to_dict(const gpad_settings *s) {
    PyObject *d = PyDict_New(), *v;
    size_t i;
    if (!d) return NULL;
    for (i = 0; i < N_SETTINGS; ++i) {
        const char *p = (const char *)s + setting_fields[i].offset;
        switch (setting_fields[i].kind) {
        case F_INT: v = PyLong_FromLong(*(const gpad_int *)p); break;
        /* the settings table addresses fields by offsetof: p points at a gpad_real */
        /* cppcheck-suppress [invalidPointerCast] */
        case F_REAL: v = PyFloat_FromDouble(*(const gpad_real *)p); break;
        default: v = PyBool_FromLong(*(const int *)p); break;
        }
        if (!v || PyDict_SetItemString(d, setting_fields[i].name, v) < 0) {
            Py_XDECREF(v);
            Py_DECREF(d);
            return NULL;
        }
        Py_DECREF(v);
    }
    return d;
}

/* Apply keyword arguments onto *s; unknown names and wrong types raise. */
static int apply_settings(gpad_settings *s, PyObject *kwargs) {
    PyObject *key, *value;
    Py_ssize_t pos = 0;
    const char *bad = NULL;
    if (kwargs)
        while (PyDict_Next(kwargs, &pos, &key, &value)) {
            const char *name = PyUnicode_AsUTF8(key);
            size_t i;
            char *p;
            if (!name) return -1;
            for (i = 0; i < N_SETTINGS; ++i)
                if (strcmp(name, setting_fields[i].name) == 0) break;
            if (i == N_SETTINGS) {
                PyErr_Format(PyExc_TypeError, "unknown GPAD setting '%s'", name);
                return -1;
            }
            p = (char *)s + setting_fields[i].offset;
            if (setting_fields[i].kind == F_REAL) {
                double v = PyFloat_AsDouble(value);
                if (v == -1.0 && PyErr_Occurred()) return -1;
                /* cppcheck-suppress [invalidPointerCast] */
                *(gpad_real *)p = (gpad_real)v; /* a gpad_real field by offsetof */
            } else {
                long v;
                if (PyFloat_Check(value) || (setting_fields[i].kind == F_FLAG && !PyBool_Check(value) &&
                                             !PyLong_Check(value))) {
                    PyErr_Format(PyExc_TypeError, "GPAD setting '%s' must be %s", name,
                                 setting_fields[i].kind == F_FLAG ? "a bool" : "an int");
                    return -1;
                }
                v = PyLong_AsLong(value);
                if (v == -1 && PyErr_Occurred()) return -1;
                if (v < -2147483647L || v > 2147483647L) v = -1; /* rejected by the validator */
                if (setting_fields[i].kind == F_INT) *(gpad_int *)p = (gpad_int)v;
                else *(int *)p = (int)v;
            }
        }
    if (gpad_validate_settings(s, &bad) != GPAD_OK) {
        PyErr_Format(PyExc_ValueError, "GPAD setting '%s' is out of range", bad ? bad : "?");
        return -1;
    }
    return 0;
}

/* ---- array checks ---------------------------------------------------------------------- */
/* A 1-D C-contiguous array of the build's dtype and length `len`, borrowed without a copy. */
static PyArrayObject *hot_vector(PyObject *obj, npy_intp len, const char *name) {
    PyArrayObject *a;
    if (!PyArray_Check(obj)) {
        PyErr_Format(PyExc_ValueError, "%s must be a numpy array of dtype " NPY_REAL_NAME, name);
        return NULL;
    }
    a = (PyArrayObject *)obj;
    if (PyArray_TYPE(a) != NPY_REAL) {
        PyErr_Format(PyExc_ValueError, "%s has dtype %s; this solver takes " NPY_REAL_NAME " without conversion",
                     name, PyArray_DESCR(a)->typeobj->tp_name);
        return NULL;
    }
    if (PyArray_NDIM(a) != 1 || PyArray_DIM(a, 0) != len) {
        PyErr_Format(PyExc_ValueError, "%s must have shape (%zd,)", name, (Py_ssize_t)len);
        return NULL;
    }
    if (!PyArray_IS_C_CONTIGUOUS(a)) {
        PyErr_Format(PyExc_ValueError, "%s must be C-contiguous", name);
        return NULL;
    }
    return a;
}

/* A 2-D matrix as a C-contiguous copy in the build's dtype (setup only). */
static PyArrayObject *setup_matrix(PyObject *obj, npy_intp rows, npy_intp cols, const char *name) {
    PyArrayObject *a = (PyArrayObject *)PyArray_FROMANY(obj, NPY_REAL, 2, 2, NPY_ARRAY_CARRAY | NPY_ARRAY_ENSURECOPY | NPY_ARRAY_FORCECAST);
    if (!a) {
        PyErr_Clear();
        PyErr_Format(PyExc_ValueError, "%s must be a 2-D array of numbers", name);
        return NULL;
    }
    if ((rows >= 0 && PyArray_DIM(a, 0) != rows) || (cols >= 0 && PyArray_DIM(a, 1) != cols)) {
        if (rows >= 0)
            PyErr_Format(PyExc_ValueError, "%s has shape (%zd, %zd), expected (%zd, %zd)", name,
                         (Py_ssize_t)PyArray_DIM(a, 0), (Py_ssize_t)PyArray_DIM(a, 1), (Py_ssize_t)rows,
                         (Py_ssize_t)(cols >= 0 ? cols : PyArray_DIM(a, 1)));
        else /* any number of rows: only the columns are wrong */
            PyErr_Format(PyExc_ValueError, "%s has shape (%zd, %zd), expected (m, %zd): one column per variable",
                         name, (Py_ssize_t)PyArray_DIM(a, 0), (Py_ssize_t)PyArray_DIM(a, 1), (Py_ssize_t)cols);
        Py_DECREF(a);
        return NULL;
    }
    return a;
}

static PyObject *raise_gpad(int err, const char *what) {
    PyObject *kind = (err == GPAD_ERR_NOT_FINITE || err == GPAD_ERR_NOT_POSITIVE_DEFINITE) ? InvalidInputError
                                                                                          : PyExc_ValueError;
    if (err == GPAD_ERR_NOT_SETUP) kind = PyExc_RuntimeError;
    PyErr_Format(kind, "%s: %s", what, gpad_error_message(err));
    return NULL;
}

/* ---- Solver type ----------------------------------------------------------------------- */
static int Solver_init(SolverObject *self, PyObject *args, PyObject *kwargs) {
    PyObject *h_obj, *g_obj;
    PyArrayObject *h = NULL, *g = NULL;
    size_t bytes;
    int err;
    if (!PyArg_ParseTuple(args, "OO", &h_obj, &g_obj)) return -1;
    gpad_default_settings(&self->settings);
    if (apply_settings(&self->settings, kwargs) < 0) return -1;
    if (!(h = setup_matrix(h_obj, -1, -1, "H"))) return -1;
    if (PyArray_DIM(h, 0) != PyArray_DIM(h, 1) || PyArray_DIM(h, 0) < 1) {
        PyErr_SetString(PyExc_ValueError, "H must be square and non-empty");
        Py_DECREF(h);
        return -1;
    }
    if (!(g = setup_matrix(g_obj, -1, PyArray_DIM(h, 0), "G"))) {
        Py_DECREF(h);
        return -1;
    }
    self->n = (gpad_int)PyArray_DIM(h, 0);
    self->m = (gpad_int)PyArray_DIM(g, 0);
    bytes = gpad_workspace_size(self->n, self->m);
    PyMem_Free(self->workspace);
    self->solver = NULL;
    self->workspace = PyMem_Malloc(bytes);
    if (!self->workspace) {
        Py_DECREF(h);
        Py_DECREF(g);
        PyErr_NoMemory();
        return -1;
    }
    err = gpad_setup(&self->solver, self->workspace, bytes, self->n, self->m,
                     (const gpad_real *)PyArray_DATA(h), (const gpad_real *)PyArray_DATA(g), &self->settings);
    Py_DECREF(h);
    Py_DECREF(g);
    if (err != GPAD_OK) {
        raise_gpad(err, "GPAD setup");
        return -1;
    }
    return 0;
}

static void Solver_dealloc(SolverObject *self) {
    PyMem_Free(self->workspace);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

static int check_ready(const SolverObject *self) {
    if (!self->solver) {
        PyErr_SetString(PyExc_RuntimeError, "solver not set up");
        return -1;
    }
    if (self->busy) {
        PyErr_SetString(PyExc_RuntimeError, "this solver is already solving in another thread");
        return -1;
    }
    return 0;
}

static PyObject *Solver_solve(SolverObject *self, PyObject *args) {
    PyObject *c_obj, *b_obj, *w_obj, *info_obj;
    PyArrayObject *c, *b;
    npy_intp dims[1];
    gpad_info info;
    struct timespec t0, t1;
    int err;
    if (check_ready(self) < 0) return NULL;
    if (!PyArg_ParseTuple(args, "OO", &c_obj, &b_obj)) return NULL;
    if (!(c = hot_vector(c_obj, self->n, "c")) || !(b = hot_vector(b_obj, self->m, "b"))) return NULL;
    dims[0] = self->n;
    if (!(w_obj = PyArray_SimpleNew(1, dims, NPY_REAL))) return NULL;
    { /* an infeasible QP leaves w untouched: make that NaN, flagged by info.status */
        gpad_real *w = (gpad_real *)PyArray_DATA((PyArrayObject *)w_obj);
        npy_intp i;
        for (i = 0; i < dims[0]; ++i) w[i] = (gpad_real)NAN;
    }
    self->busy = 1;
    Py_BEGIN_ALLOW_THREADS
    clock_gettime(CLOCK_MONOTONIC, &t0);
    err = gpad_solve(self->solver, (const gpad_real *)PyArray_DATA(c), (const gpad_real *)PyArray_DATA(b),
                     (gpad_real *)PyArray_DATA((PyArrayObject *)w_obj), &info);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    Py_END_ALLOW_THREADS
    self->busy = 0;
    if (err != GPAD_OK) {
        Py_DECREF(w_obj);
        return raise_gpad(err, "GPAD solve");
    }
    if (!(info_obj = PyStructSequence_New(&InfoType))) {
        Py_DECREF(w_obj);
        return NULL;
    }
    PyStructSequence_SET_ITEM(info_obj, INFO_STATUS, PyLong_FromLong(info.status));
    PyStructSequence_SET_ITEM(info_obj, INFO_STATUS_TEXT, PyUnicode_FromString(gpad_status_message(info.status)));
    PyStructSequence_SET_ITEM(info_obj, INFO_ITERATIONS, PyLong_FromLong(info.iterations));
    PyStructSequence_SET_ITEM(info_obj, INFO_RESTARTS, PyLong_FromLong(info.restarts));
    PyStructSequence_SET_ITEM(info_obj, INFO_EXACT_FINISH_STEPS, PyLong_FromLong(info.exact_finish_steps));
    PyStructSequence_SET_ITEM(info_obj, INFO_OBJECTIVE, PyFloat_FromDouble(info.objective));
    PyStructSequence_SET_ITEM(info_obj, INFO_MAX_VIOLATION, PyFloat_FromDouble(info.max_violation));
    PyStructSequence_SET_ITEM(info_obj, INFO_GAP, PyFloat_FromDouble(info.gap));
    PyStructSequence_SET_ITEM(info_obj, INFO_SOLVE_TIME, PyFloat_FromDouble((double)(t1.tv_sec - t0.tv_sec) +
                                                              1e-9 * (double)(t1.tv_nsec - t0.tv_nsec)));
    PyStructSequence_SET_ITEM(info_obj, INFO_DUAL_NORM, PyFloat_FromDouble(info.dual_norm));
    if (PyErr_Occurred()) {
        Py_DECREF(w_obj);
        Py_DECREF(info_obj);
        return NULL;
    }
    return Py_BuildValue("NN", w_obj, info_obj);
}

/* cppcheck-suppress [constParameterCallback] */ /* CPython's method signature */
static PyObject *Solver_get_duals(SolverObject *self, PyObject *Py_UNUSED(ignored)) {
    npy_intp dims[1];
    PyObject *out;
    if (check_ready(self) < 0) return NULL;
    dims[0] = self->m;
    if (!(out = PyArray_SimpleNew(1, dims, NPY_REAL))) return NULL;
    gpad_get_duals(self->solver, (gpad_real *)PyArray_DATA((PyArrayObject *)out));
    return out;
}

static PyObject *Solver_set_duals(SolverObject *self, PyObject *arg) {
    PyArrayObject *lam;
    int err;
    if (check_ready(self) < 0) return NULL;
    if (!(lam = hot_vector(arg, self->m, "lambda"))) return NULL;
    if ((err = gpad_set_duals(self->solver, (const gpad_real *)PyArray_DATA(lam))) != GPAD_OK)
        return raise_gpad(err, "GPAD set_duals");
    Py_RETURN_NONE;
}

static PyObject *Solver_reset_duals(SolverObject *self, PyObject *Py_UNUSED(ignored)) {
    if (check_ready(self) < 0) return NULL;
    gpad_reset_duals(self->solver);
    Py_RETURN_NONE;
}

static PyObject *Solver_update_settings(SolverObject *self, PyObject *args, PyObject *kwargs) {
    gpad_settings s = self->settings;
    int err;
    if (check_ready(self) < 0) return NULL;
    if (PyTuple_GET_SIZE(args) != 0) {
        PyErr_SetString(PyExc_TypeError, "update_settings takes keyword arguments only");
        return NULL;
    }
    if (kwargs) {
        static const char *fixed[] = {"scale_variables", "scale_rows", "remove_duplicates", "jacobi"};
        size_t i;
        for (i = 0; i < 4; ++i)
            if (PyDict_GetItemString(kwargs, fixed[i])) {
                PyErr_Format(PyExc_ValueError, "GPAD setting '%s' is fixed at setup; build a new Solver", fixed[i]);
                return NULL;
            }
    }
    if (apply_settings(&s, kwargs) < 0) return NULL;
    if ((err = gpad_update_settings(self->solver, &s)) != GPAD_OK) return raise_gpad(err, "GPAD update_settings");
    self->settings = s;
    Py_RETURN_NONE;
}

static PyObject *Solver_certify(SolverObject *self, PyObject *args) {
    PyObject *margin_obj;
    PyArrayObject *margin;
    double gap_bound;
    gpad_real bound = 0;
    int err;
    if (check_ready(self) < 0) return NULL;
    if (!PyArg_ParseTuple(args, "Od:certify", &margin_obj, &gap_bound)) return NULL;
    /* setup-time call: any real array is converted (the hot path takes no conversion) */
    margin = (PyArrayObject *)PyArray_FROMANY(margin_obj, NPY_REAL, 1, 1, NPY_ARRAY_IN_ARRAY | NPY_ARRAY_FORCECAST);
    if (!margin) return NULL;
    if (PyArray_DIM(margin, 0) != self->m) {
        PyErr_Format(PyExc_ValueError, "row_margin must have shape (%zd,)", (Py_ssize_t)self->m);
        Py_DECREF(margin);
        return NULL;
    }
    err = gpad_certify(self->solver, (const gpad_real *)PyArray_DATA(margin), (gpad_real)gap_bound, &bound);
    Py_DECREF(margin);
    if (err == GPAD_ERR_BAD_SETTINGS) {
        PyErr_SetString(PyExc_ValueError, "GPAD certify: every row_margin must be finite and > 0 and gap_bound "
                                          "finite and >= 0");
        return NULL;
    }
    if (err != GPAD_OK) return raise_gpad(err, "GPAD certify");
    self->settings.dual_bound = bound;
    return PyFloat_FromDouble(bound);
}

static PyObject *Solver_get_settings(SolverObject *self, void *Py_UNUSED(closure)) {
    return settings_to_dict(&self->settings);
}
static PyObject *Solver_get_n(SolverObject *self, void *Py_UNUSED(c)) { return PyLong_FromLong(self->n); }
static PyObject *Solver_get_m(SolverObject *self, void *Py_UNUSED(c)) { return PyLong_FromLong(self->m); }
/* cppcheck-suppress [constParameterCallback] */ /* CPython's getter signature */
static PyObject *Solver_get_lipschitz(SolverObject *self, void *Py_UNUSED(c)) {
    return PyFloat_FromDouble(gpad_lipschitz(self->solver));
}
/* cppcheck-suppress [constParameterCallback] */ /* CPython's getter signature */
static PyObject *Solver_get_reduced_rows(SolverObject *self, void *Py_UNUSED(c)) {
    return PyLong_FromLong(gpad_reduced_rows(self->solver));
}
/* cppcheck-suppress [constParameterCallback] */ /* CPython's getter signature */
static PyObject *Solver_get_iteration_bound(SolverObject *self, void *Py_UNUSED(c)) {
    return PyLong_FromLong(gpad_iteration_bound(self->solver));
}

static PyMethodDef Solver_methods[] = {
    {"solve", (PyCFunction)Solver_solve, METH_VARARGS,
     "solve(c, b) -> (w, info): c (n,), b (m,) C-contiguous arrays of the solver's dtype."},
    {"get_duals", (PyCFunction)Solver_get_duals, METH_NOARGS, "Duals of the last solve, one per original row."},
    {"set_duals", (PyCFunction)Solver_set_duals, METH_O, "Set the duals used as the next warm start."},
    {"reset_duals", (PyCFunction)Solver_reset_duals, METH_NOARGS, "Forget the warm start."},
    {"certify", (PyCFunction)Solver_certify, METH_VARARGS,
     "certify(row_margin, gap_bound) -> B: every QP to come has a w^ with b - G w^ >= row_margin > 0 "
     "and V(w^) - V* <= gap_bound; sets dual_bound = B and the certified iteration bound."},
    {"update_settings", (PyCFunction)(void (*)(void))Solver_update_settings, METH_VARARGS | METH_KEYWORDS,
     "Change settings that need no new setup (tolerances, cap, warm start, restart, checks)."},
    {NULL, NULL, 0, NULL}};

static PyGetSetDef Solver_getset[] = {
    {"settings", (getter)Solver_get_settings, NULL, "settings in force (a copy)", NULL},
    {"n", (getter)Solver_get_n, NULL, "number of variables", NULL},
    {"m", (getter)Solver_get_m, NULL, "number of constraint rows", NULL},
    {"lipschitz", (getter)Solver_get_lipschitz, NULL, "L = ||G H^-1 G'||_2 of the scaled, merged dual", NULL},
    {"reduced_rows", (getter)Solver_get_reduced_rows, NULL, "rows left after merging duplicates", NULL},
    {"iteration_bound", (getter)Solver_get_iteration_bound, NULL, "certified iteration bound, 0 if none", NULL},
    {NULL, NULL, NULL, NULL, NULL}};

static PyTypeObject SolverType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "sixton_gpad." MODULE_NAME ".Solver",
    .tp_basicsize = sizeof(SolverObject),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "GPAD solver of min 1/2 w'Hw + c'w s.t. Gw <= b: Solver(H, G, **settings).",
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)Solver_init,
    .tp_dealloc = (destructor)Solver_dealloc,
    .tp_methods = Solver_methods,
    .tp_getset = Solver_getset,
};

static PyObject *module_default_settings(PyObject *Py_UNUSED(m), PyObject *Py_UNUSED(a)) {
    gpad_settings s;
    gpad_default_settings(&s);
    return settings_to_dict(&s);
}

static PyObject *module_workspace_size(PyObject *Py_UNUSED(m), PyObject *args) {
    int n, rows;
    if (!PyArg_ParseTuple(args, "ii:workspace_size", &n, &rows)) return NULL;
    if (n < 1 || rows < 0) {
        PyErr_SetString(PyExc_ValueError, "workspace_size(n, m) needs n >= 1 and m >= 0");
        return NULL;
    }
    return PyLong_FromSize_t(gpad_workspace_size(n, rows));
}

static PyMethodDef module_methods[] = {
    {"default_settings", module_default_settings, METH_NOARGS, "The C defaults (GPAD_DEFAULT_*) as a dict."},
    {"workspace_size", module_workspace_size, METH_VARARGS,
     "workspace_size(n, m) -> bytes of workspace gpad_setup needs in this build (gpad_workspace_size)."},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module_def = {PyModuleDef_HEAD_INIT, MODULE_NAME,
                                        "GPAD QP solver (" GPAD_PRECISION_NAME " build).", -1, module_methods,
                                        NULL, NULL, NULL, NULL};

PyMODINIT_FUNC MODULE_INIT(void) {
    PyObject *m;
    import_array();
    if (PyType_Ready(&SolverType) < 0) return NULL;
    if (InfoType.tp_name == NULL && PyStructSequence_InitType2(&InfoType, &info_desc) < 0) return NULL;
    if (!(m = PyModule_Create(&module_def))) return NULL;
    InvalidInputError = PyErr_NewExceptionWithDoc("sixton_gpad." MODULE_NAME ".InvalidInputError",
                                                   "The QP data has NaN/inf or H is not positive definite.",
                                                   PyExc_ValueError, NULL);
    Py_INCREF(&SolverType);
    Py_INCREF(&InfoType);
    if (!InvalidInputError || PyModule_AddObject(m, "Solver", (PyObject *)&SolverType) < 0 ||
        PyModule_AddObject(m, "SolveInfo", (PyObject *)&InfoType) < 0 ||
        PyModule_AddObject(m, "InvalidInputError", InvalidInputError) < 0 ||
        PyModule_AddStringConstant(m, "PRECISION", GPAD_PRECISION_NAME) < 0 ||
        PyModule_AddIntConstant(m, "SOLVED", GPAD_SOLVED) < 0 ||
        PyModule_AddIntConstant(m, "MAX_ITERATIONS", GPAD_MAX_ITERATIONS) < 0 ||
        PyModule_AddIntConstant(m, "ITERATION_BOUND_SATURATED", GPAD_ITERATION_BOUND_SATURATED) < 0 ||
        PyModule_AddIntConstant(m, "PRIMAL_INFEASIBLE", GPAD_PRIMAL_INFEASIBLE) < 0 ||
        PyModule_AddIntConstant(m, "INVALID_INPUT", GPAD_INVALID_INPUT) < 0 ||
        PyModule_AddIntConstant(m, "SOLVED_INACCURATE", GPAD_SOLVED_INACCURATE) < 0) {
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
