"""The state machines of the packaged FMUs where FMI 3.0 and FMI 2.0 differ, through fmpy's
wrappers and the binaries' raw C functions:

- leaving initialization mode initializes the model once, in Model Exchange as in
  Co-Simulation (both versions; the plant logs each initialization under logEvents);
- fmi3GetNumberOfContinuousStates and fmi3GetNumberOfEventIndicators can only be called in
  Model Exchange (FMI 3.0, 2.3.2): a Co-Simulation instance refuses them by name;
- after fmi3Error only a restored FMU state, fmi3Reset or fmi3FreeInstance go on (FMI 3.0,
  2.2.3): a get is refused in the error state, where FMI 2.0's table allows it.
"""

import ctypes

import pytest
from fmpy import extract, read_model_description
from fmpy import fmi2
from fmpy.fmi2 import FMU2Model, FMU2Slave
from fmpy.fmi3 import FMU3Model, FMU3Slave

from closed_loop_support import packaged  # noqa: F401  (fixture)

FMI3_OK, FMI3_ERROR = 0, 3


@pytest.fixture(scope="module")
def plant3(packaged):  # noqa: F811
    path = packaged["Puma560.fmu"].parent / "fmi3" / "Puma560.fmu"
    assert path.is_file(), f"{path} was not built"
    return str(path)


@pytest.fixture(scope="module")
def plant2(packaged):  # noqa: F811
    return str(packaged["Puma560.fmu"])


def fmi3_log(messages):
    def log(env, status, category, message):
        messages.append(message.decode())
    return log


def initializations(messages):
    return [m for m in messages if m.startswith("initialized:")]


def test_fmi3_model_exchange_initializes_the_model_once(plant3):
    md = read_model_description(plant3)
    folder = extract(plant3)
    for interface in (FMU3Model, FMU3Slave):
        messages = []
        m = interface(guid=md.guid, unzipDirectory=folder, modelIdentifier="Puma560",
                      instanceName="once")
        m.instantiate(loggingOn=True, logMessage=fmi3_log(messages))
        m.enterInitializationMode(startTime=0.0)
        assert initializations(messages) == []
        m.exitInitializationMode()
        assert len(initializations(messages)) == 1, (interface.__name__, messages)
        m.terminate()
        m.freeInstance()


def test_fmi2_model_exchange_initializes_the_model_once(plant2):
    md = read_model_description(plant2)
    folder = extract(plant2)
    for interface in (FMU2Model, FMU2Slave):
        messages = []

        def log(component, instance_name, status, category, message):
            messages.append(message.decode())

        callbacks = fmi2.fmi2CallbackFunctions(
            logger=fmi2.fmi2CallbackLoggerTYPE(log),
            allocateMemory=fmi2.defaultCallbacks.allocateMemory,
            freeMemory=fmi2.defaultCallbacks.freeMemory)
        m = interface(guid=md.guid, unzipDirectory=folder, modelIdentifier="Puma560",
                      instanceName="once")
        m.instantiate(callbacks=callbacks, loggingOn=True)
        m.setupExperiment(startTime=0.0)
        m.enterInitializationMode()
        m.exitInitializationMode()
        assert len(initializations(messages)) == 1, (interface.__name__, messages)
        m.terminate()
        m.freeInstance()


def count_call(m, name):
    """fmi3GetNumberOf*(instance, &n) on the binary itself: (status, n)."""
    function = getattr(m.dll, name)
    function.argtypes = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_size_t)]
    function.restype = ctypes.c_int
    n = ctypes.c_size_t(12345)
    return function(m.component, ctypes.byref(n)), n.value


def test_the_numbers_of_states_and_indicators_are_model_exchange_only(plant3):
    md = read_model_description(plant3)
    folder = extract(plant3)
    messages = []
    me = FMU3Model(guid=md.guid, unzipDirectory=folder, modelIdentifier="Puma560",
                   instanceName="me")
    me.instantiate(logMessage=fmi3_log(messages))
    assert count_call(me, "fmi3GetNumberOfContinuousStates") == (FMI3_OK, 6)
    assert count_call(me, "fmi3GetNumberOfEventIndicators") == (FMI3_OK, 0)
    me.freeInstance()

    cs = FMU3Slave(guid=md.guid, unzipDirectory=folder, modelIdentifier="Puma560",
                   instanceName="cs")
    cs.instantiate(logMessage=fmi3_log(messages))
    for name in ("fmi3GetNumberOfContinuousStates", "fmi3GetNumberOfEventIndicators"):
        status, n = count_call(cs, name)
        assert status == FMI3_ERROR and n == 12345, (name, status, n)
        assert any(m.startswith(name) and "Model Exchange function" in m and "Co-Simulation" in m
                   for m in messages), messages
        cs.reset()
    cs.freeInstance()


def test_fmi3_refuses_gets_in_the_error_state(plant3):
    md = read_model_description(plant3)
    folder = extract(plant3)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    messages = []
    cs = FMU3Slave(guid=md.guid, unzipDirectory=folder, modelIdentifier="Puma560",
                   instanceName="error")
    cs.instantiate(logMessage=fmi3_log(messages))
    assert cs.getFloat64([vr["q0"]], nValues=3) == [0.0, 0.0, 0.0]  # a parameter, Instantiated
    with pytest.raises(Exception):
        cs.exitInitializationMode()  # out of sequence: the error state
    with pytest.raises(Exception):
        cs.getFloat64([vr["q0"]], nValues=3)
    assert any(m.startswith("fmi3GetFloat64: not allowed in state 'Error'") for m in messages), messages
    cs.reset()  # the way out
    assert cs.getFloat64([vr["q0"]], nValues=3) == [0.0, 0.0, 0.0]
    cs.freeInstance()


def test_fmi2_allows_gets_in_the_error_state(plant2):
    """FMI 2.0's state table (4.2.4) allows fmi2GetReal in the error state, for diagnosis."""
    md = read_model_description(plant2)
    folder = extract(plant2)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    cs = FMU2Slave(guid=md.guid, unzipDirectory=folder, modelIdentifier="Puma560",
                   instanceName="error")
    cs.instantiate()
    with pytest.raises(Exception):
        cs.exitInitializationMode()
    assert cs.getReal([vr["q0[2]"]]) == [0.0]
    cs.freeInstance()
