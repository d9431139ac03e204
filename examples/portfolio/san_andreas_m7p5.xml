<?xml version="1.0" encoding="utf-8"?>
<!-- A San Andreas (peninsula and north coast) -like rupture: M 7.5, right-lateral,
     vertical, 0-14 km, from near Woodside to near Bolinas, about 95 km. Illustrative. -->
<nrml xmlns="http://openquake.org/xmlns/nrml/0.5">
  <singlePlaneRupture>
    <magnitude>7.5</magnitude>
    <rake>180.0</rake>
    <hypocenter lat="37.70" lon="-122.50" depth="9.0"/>
    <planarSurface strike="320.5" dip="90.0">
      <topLeft lon="-122.20" lat="37.33" depth="0.0"/>
      <topRight lon="-122.78" lat="37.99" depth="0.0"/>
      <bottomLeft lon="-122.20" lat="37.33" depth="14.0"/>
      <bottomRight lon="-122.78" lat="37.99" depth="14.0"/>
    </planarSurface>
  </singlePlaneRupture>
</nrml>
