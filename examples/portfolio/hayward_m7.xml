<?xml version="1.0" encoding="utf-8"?>
<!-- A Hayward-like rupture: M 7.0, right-lateral strike-slip, vertical, 0-12 km deep,
     from Fremont (south) to Point Pinole (north), about 72 km along N36W. Illustrative:
     the geometry follows the fault's mapped trace, not a published scenario. -->
<nrml xmlns="http://openquake.org/xmlns/nrml/0.5">
  <singlePlaneRupture>
    <magnitude>7.0</magnitude>
    <rake>180.0</rake>
    <hypocenter lat="37.72" lon="-122.12" depth="8.0"/>
    <planarSurface strike="324.3" dip="90.0">
      <topLeft lon="-121.88" lat="37.46" depth="0.0"/>
      <topRight lon="-122.36" lat="37.99" depth="0.0"/>
      <bottomLeft lon="-121.88" lat="37.46" depth="12.0"/>
      <bottomRight lon="-122.36" lat="37.99" depth="12.0"/>
    </planarSurface>
  </singlePlaneRupture>
</nrml>
