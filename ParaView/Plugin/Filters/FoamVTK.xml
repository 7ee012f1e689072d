<ServerManagerConfiguration>
  <!-- FoamVTK: the sources and filters in ParaView's menus (Sources > Foam, Filters > Foam). -->
  <ProxyGroup name="sources">
    <SourceProxy name="FoamCoarsening" class="vtkFoamSource" label="Foam Coarsening">
      <Documentation short_help="A coarsening two-dimensional dry foam, one frame per time step."
        long_help="The quasi-static vertex model of Kelager and Erleben: gas exchange, T1 and T2 events, and at every step the exact equilibrium of Plateau's and Laplace-Young's laws.">
        A random foam (or the network of a .vtp file) coarsens: bubbles exchange gas, films flip
        (T1), small bubbles vanish (T2), and every frame is the equilibrium of its bubbles'
        target areas. The time slider runs the coarsening: frames are computed forward and kept,
        so going back is instant. Output Cells: one polygon per bubble (ExcessPressure, Sides,
        Area, BubbleId, ...). Output Films: the films as polylines (Curvature, Length, BubbleIds).
      </Documentation>
      <StringVectorProperty name="FileName" label="Start File" command="SetFileName"
        number_of_elements="1" default_values="" panel_visibility="advanced">
        <FileListDomain name="files"/>
        <Documentation>Start from the network of this .vtp file (ours, or plain polygons) instead of a random foam.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="NumberOfCells" label="Number Of Cells" command="SetNumberOfCells" number_of_elements="1"
        default_values="300">
        <IntRangeDomain name="range" min="3" max="20000000"/>
        <Documentation>Cells of the random start (Voronoi, honeycomb).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Boundary" label="Boundary" command="SetBoundary" number_of_elements="1"
        default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Free"/>
          <Entry value="1" text="Periodic"/>
        </EnumerationDomain>
        <Documentation>Free: a cluster in the atmosphere (the ghost bubble). Periodic: a torus.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="Seed" label="Seed" command="SetSeed" number_of_elements="1"
        default_values="1">
        <Documentation>Random seed: the same seed gives the same foam.</Documentation>
      </IdTypeVectorProperty>
      <IntVectorProperty name="LloydIterations" label="Lloyd Iterations" command="SetLloydIterations" number_of_elements="1"
        default_values="0">
        <IntRangeDomain name="range" min="0" max="1000"/>
        <Documentation>Lloyd relaxation of the Voronoi sites: more ordered foams.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Polydispersity" label="Polydispersity" command="SetPolydispersity" number_of_elements="1"
        default_values="0.0">
        <DoubleRangeDomain name="range" min="0" max="10"/>
        <Documentation>Coefficient of variation of log-normal factors on the target areas.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="GasModel" label="Gas Model" command="SetGasModel" number_of_elements="1"
        default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Imposed (von Neumann)"/>
          <Entry value="1" text="Diffusion"/>
          <Entry value="2" text="None"/>
        </EnumerationDomain>
        <Documentation>Imposed: each cell's target area changes by von Neumann's law (paper eq. 14). Diffusion: gas flows through the films by their pressure differences. None: no gas exchange.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Gamma" label="Gamma" command="SetGamma" number_of_elements="1"
        default_values="0.00025">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Film tension.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Kappa" label="Kappa" command="SetKappa" number_of_elements="1"
        default_values="100.0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Gas diffusion constant.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="TimeStep" label="Time Step" command="SetTimeStep" number_of_elements="1"
        default_values="1.0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Time between two frames (dt).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="NumberOfSteps" label="Number Of Steps" command="SetNumberOfSteps" number_of_elements="1"
        default_values="100">
        <IntRangeDomain name="range" min="0" max="100000000"/>
        <Documentation>Steps announced to the time slider.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="T1Distance" label="T1 Distance" command="SetT1Distance" number_of_elements="1"
        default_values="0.05" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Films shorter than this flip (T1).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="T2Area" label="T2 Area" command="SetT2Area" number_of_elements="1"
        default_values="0.05" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Three-sided cells with a target area below this vanish (T2).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="AreaTolerance" label="Area Tolerance" command="SetAreaTolerance" number_of_elements="1"
        default_values="1e-09" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Equilibrium: largest relative area error.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="AngleTolerance" label="Angle Tolerance" command="SetAngleTolerance" number_of_elements="1"
        default_values="1e-07" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Equilibrium: largest angle error (radians).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="MaximumIterations" label="Maximum Iterations" command="SetMaximumIterations" number_of_elements="1"
        default_values="100" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="1000000"/>
        <Documentation>Newton iterations per step.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="MaximumCachedFrames" label="Maximum Cached Frames" command="SetMaximumCachedFrames" number_of_elements="1"
        default_values="200" panel_visibility="advanced">
        <IntRangeDomain name="range" min="2" max="100000000"/>
        <Documentation>Frames kept for going back in time.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TimestepValues" repeatable="1" information_only="1">
        <TimeStepsInformationHelper/>
      </DoubleVectorProperty>
      <OutputPort name="Cells" index="0"/>
      <OutputPort name="Films" index="1"/>
      <Hints>
        <ShowInMenu category="Foam"/>
      </Hints>
    </SourceProxy>
    <SourceProxy name="FoamGenerator" class="vtkFoamGenerator" label="Foam Generator">
      <Documentation short_help="A random or exact two-dimensional foam network (straight films, not relaxed).">
        Voronoi and honeycomb networks (free or periodic), and the exact double bubble, triple
        bubble and flower.
      </Documentation>
      <IntVectorProperty name="Kind" label="Kind" command="SetKind" number_of_elements="1"
        default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Voronoi"/>
          <Entry value="1" text="Honeycomb"/>
          <Entry value="2" text="Double Bubble"/>
          <Entry value="3" text="Triple Bubble"/>
          <Entry value="4" text="Flower"/>
        </EnumerationDomain>
        <Documentation>The kind of network.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfCells" label="Number Of Cells" command="SetNumberOfCells" number_of_elements="1"
        default_values="300">
        <IntRangeDomain name="range" min="3" max="20000000"/>
        <Documentation>Cells of the random start (Voronoi, honeycomb).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Boundary" label="Boundary" command="SetBoundary" number_of_elements="1"
        default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Free"/>
          <Entry value="1" text="Periodic"/>
        </EnumerationDomain>
        <Documentation>Free: a cluster in the atmosphere (the ghost bubble). Periodic: a torus.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="Seed" label="Seed" command="SetSeed" number_of_elements="1"
        default_values="1">
        <Documentation>Random seed: the same seed gives the same foam.</Documentation>
      </IdTypeVectorProperty>
      <IntVectorProperty name="LloydIterations" label="Lloyd Iterations" command="SetLloydIterations" number_of_elements="1"
        default_values="0">
        <IntRangeDomain name="range" min="0" max="1000"/>
        <Documentation>Lloyd relaxation of the Voronoi sites: more ordered foams.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Polydispersity" label="Polydispersity" command="SetPolydispersity" number_of_elements="1"
        default_values="0.0">
        <DoubleRangeDomain name="range" min="0" max="10"/>
        <Documentation>Coefficient of variation of log-normal factors on the target areas.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="AreaRatio" label="Area Ratio" command="SetAreaRatio" number_of_elements="1"
        default_values="1.0">
        <DoubleRangeDomain name="range" min="1e-06" max="1000000.0"/>
        <Documentation>Double bubble: area of the second cell over the first.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Sides" label="Sides" command="SetSides" number_of_elements="1"
        default_values="5">
        <IntRangeDomain name="range" min="3" max="1000"/>
        <Documentation>Flower: sides of the central cell.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="GhostPressure" label="Ghost Pressure" command="SetGhostPressure" number_of_elements="1"
        default_values="1.0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Pressure of the atmosphere (and initial pressure of the cells).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Gamma" label="Gamma" command="SetGamma" number_of_elements="1"
        default_values="0.00025" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Film tension (the exact bubbles' pressures).</Documentation>
      </DoubleVectorProperty>
      <Hints>
        <ShowInMenu category="Foam"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
  <ProxyGroup name="filters">
    <SourceProxy name="FoamRelax" class="vtkFoamRelax" label="Foam Relax">
      <Documentation short_help="Brings any polygonal cell network to its equilibrium.">
        Any polygon network (ours, a Voronoi tessellation, a segmented image; periodic ones as a
        torus) to the equilibrium of its target areas (a TargetArea cell array, or the polygons'
        areas): films circular arcs, 120 degrees at every junction, Laplace-Young on every film.
        The saddle-point Newton solver of foam relax, with T1 flips; its report is in the
        output's field data (FoamRelaxConverged, FoamRelaxIterations, FoamRelaxEnergy, ...).
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <Documentation>A trivalent polygonal cell network.</Documentation>
      </InputProperty>
      <DoubleVectorProperty name="Gamma" label="Gamma" command="SetGamma" number_of_elements="1"
        default_values="0.00025">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Film tension.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="T1Distance" label="T1 Distance" command="SetT1Distance" number_of_elements="1"
        default_values="0.05">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Films shorter than this flip (T1); 0: no flips.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="AreaTolerance" label="Area Tolerance" command="SetAreaTolerance" number_of_elements="1"
        default_values="1e-09" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Largest relative area error.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="AngleTolerance" label="Angle Tolerance" command="SetAngleTolerance" number_of_elements="1"
        default_values="1e-07" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Largest angle error (radians).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="MaximumIterations" label="Maximum Iterations" command="SetMaximumIterations" number_of_elements="1"
        default_values="200" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="1000000"/>
        <Documentation>Newton iterations at most.</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="Foam"/>
      </Hints>
    </SourceProxy>
    <SourceProxy name="FoamNetworkStatistics" class="vtkFoamNetworkStatistics" label="Foam Network Statistics">
      <Documentation short_help="Side-number statistics, Aboav-Weaire, Lewis and Desch of one cell network.">p(n), m(n), the areas and perimeters by side number (Sides table), the summary (mu2, Aboav's a, Lewis, von Neumann check), and the network with its side numbers.</Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <Documentation>A polygonal cell network: ours, a Voronoi tessellation, a segmented image.</Documentation>
      </InputProperty>
      <IntVectorProperty name="IncludeBoundary" label="Include Boundary" command="SetIncludeBoundary"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Count the cells that touch the atmosphere or an unshared edge too.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Gamma" label="Gamma" command="SetGamma" number_of_elements="1"
        default_values="0" panel_visibility="advanced">
        <Documentation>Film tension for the von Neumann check (0: the frame's).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Kappa" label="Kappa" command="SetKappa" number_of_elements="1"
        default_values="0" panel_visibility="advanced">
        <Documentation>Diffusion constant for the von Neumann check (0: the frame's).</Documentation>
      </DoubleVectorProperty>
      <OutputPort name="Sides" index="0"/>
      <OutputPort name="Summary" index="1"/>
      <OutputPort name="Network" index="2"/>
      <Hints>
        <ShowInMenu category="Foam"/>
      </Hints>
    </SourceProxy>
    <SourceProxy name="FoamCoarseningStatistics" class="vtkFoamCoarseningStatistics" label="Foam Coarsening Statistics">
      <Documentation short_help="The scaling state and von Neumann rates over all time steps of a coarsening series.">Runs over every time step of its input: per frame N, mean area, mu2, p(n), T1 and T2 (Scaling table); dA/dt by side number against von Neumann's law (Von Neumann table); the fits (Summary).</Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <Documentation>A polygonal cell network: ours, a Voronoi tessellation, a segmented image.</Documentation>
      </InputProperty>
      <IntVectorProperty name="IncludeBoundary" label="Include Boundary" command="SetIncludeBoundary"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Count the cells that touch the atmosphere or an unshared edge too.</Documentation>
      </IntVectorProperty>
      <OutputPort name="Scaling" index="0"/>
      <OutputPort name="Von Neumann" index="1"/>
      <OutputPort name="Summary" index="2"/>
      <Hints>
        <ShowInMenu category="Foam"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
