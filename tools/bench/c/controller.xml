<?xml version="1.0" encoding="UTF-8"?>
<!-- The C peer's description: only what the benchmark master reads (GUID, names, value references). -->
<fmiModelDescription fmiVersion="2.0" modelName="SyncController" guid="{c-peer-SyncController}">
  <CoSimulation modelIdentifier="SyncController"/>
  <ModelVariables>
    <ScalarVariable name="xm" valueReference="0"/>
    <ScalarVariable name="ym" valueReference="1"/>
    <ScalarVariable name="zm" valueReference="2"/>
    <ScalarVariable name="xs" valueReference="3"/>
    <ScalarVariable name="ys" valueReference="4"/>
    <ScalarVariable name="zs" valueReference="5"/>
    <ScalarVariable name="k1" valueReference="7"/>
    <ScalarVariable name="k2" valueReference="8"/>
    <ScalarVariable name="k3" valueReference="9"/>
    <ScalarVariable name="u1" valueReference="10"/>
    <ScalarVariable name="u2" valueReference="11"/>
    <ScalarVariable name="u3" valueReference="12"/>
    <ScalarVariable name="e1" valueReference="13"/>
    <ScalarVariable name="e2" valueReference="14"/>
    <ScalarVariable name="e3" valueReference="15"/>
    <ScalarVariable name="e_norm" valueReference="16"/>
    <ScalarVariable name="alpha" valueReference="17"/>
  </ModelVariables>
</fmiModelDescription>
