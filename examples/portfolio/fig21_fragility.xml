<?xml version="1.0" encoding="UTF-8"?>
<nrml xmlns="http://openquake.org/xmlns/nrml/0.5">
  <fragilityModel id="rockfrag_fig21" assetCategory="buildings" lossCategory="structural">
    <description>rockfrag assess: fig21 as built and rocking, direct multiple-stripe fragilities. Damage states: as built (asbuilt), ds1-ds4 = column drift past 0.7 / 1.5 / 2.5 / 5 %, collapse counted in every state; rocking (rocking_aXpXXXX, alpha in rad), ds1 = column damage (drift past 0.7 %), impact damage (theta/alpha past 0.25) or overturning, ds2 and ds3 = column drift past 1.5 and 2.5 % or overturning, ds4 = column drift past 5 % or overturning</description>
    <limitStates>ds1 ds2 ds3 ds4</limitStates>
    <fragilityFunction id="asbuilt" format="continuous" shape="logncdf">
      <imls imt="PGV" minIML="0.01" maxIML="1000"/>
      <params ls="ds1" mean="32.835179488529754" stddev="17.449525796941785"/>
      <params ls="ds2" mean="64.82334681079277" stddev="29.369431499386437"/>
      <params ls="ds3" mean="94.48588793926447" stddev="36.809997508551426"/>
      <params ls="ds4" mean="145.58090801469604" stddev="50.384152871187496"/>
    </fragilityFunction>
    <fragilityFunction id="rocking_a0p1047" format="continuous" shape="logncdf">
      <imls imt="PGV" minIML="0.01" maxIML="1000"/>
      <params ls="ds1" mean="45.06439737670102" stddev="19.774143957683467"/>
      <params ls="ds2" mean="101.40825320669812" stddev="58.99452848285117"/>
      <params ls="ds3" mean="101.40852500292206" stddev="58.99491488225077"/>
      <params ls="ds4" mean="101.40852520303828" stddev="58.99491517662014"/>
    </fragilityFunction>
    <fragilityFunction id="rocking_a0p1459" format="continuous" shape="logncdf">
      <imls imt="PGV" minIML="0.01" maxIML="1000"/>
      <params ls="ds1" mean="65.16194030034285" stddev="30.484259636560218"/>
      <params ls="ds2" mean="141.25908991456546" stddev="75.47985800777693"/>
      <params ls="ds3" mean="141.30922656594328" stddev="75.53160561286653"/>
      <params ls="ds4" mean="141.30942043910906" stddev="75.53184435687182"/>
    </fragilityFunction>
    <fragilityFunction id="rocking_a0p1870" format="continuous" shape="logncdf">
      <imls imt="PGV" minIML="0.01" maxIML="1000"/>
      <params ls="ds1" mean="81.33451213068179" stddev="39.93906273761271"/>
      <params ls="ds2" mean="181.21291081508943" stddev="85.7337102575404"/>
      <params ls="ds3" mean="182.52388733214906" stddev="86.29197955570295"/>
      <params ls="ds4" mean="182.54553700797516" stddev="86.31164777999071"/>
    </fragilityFunction>
    <fragilityFunction id="rocking_a0p2281" format="continuous" shape="logncdf">
      <imls imt="PGV" minIML="0.01" maxIML="1000"/>
      <params ls="ds1" mean="89.3582840237898" stddev="58.831402289799065"/>
      <params ls="ds2" mean="230.37704070352902" stddev="117.67147880702042"/>
      <params ls="ds3" mean="236.28289617921044" stddev="110.08155877877198"/>
      <params ls="ds4" mean="236.7422111219942" stddev="110.29893891588723"/>
    </fragilityFunction>
    <fragilityFunction id="rocking_a0p2693" format="continuous" shape="logncdf">
      <imls imt="PGV" minIML="0.01" maxIML="1000"/>
      <params ls="ds1" mean="86.99667309096952" stddev="72.67782506473978"/>
      <params ls="ds2" mean="256.4078718371653" stddev="155.8570193949493"/>
      <params ls="ds3" mean="261.26229934282986" stddev="103.80623143978139"/>
      <params ls="ds4" mean="262.70866580320745" stddev="101.62156498555397"/>
    </fragilityFunction>
    <fragilityFunction id="rocking_a0p3104" format="continuous" shape="logncdf">
      <imls imt="PGV" minIML="0.01" maxIML="1000"/>
      <params ls="ds1" mean="76.80214511375576" stddev="70.29277060974489"/>
      <params ls="ds2" mean="272.0130545440092" stddev="208.21180410316376"/>
      <params ls="ds3" mean="356.2508356535064" stddev="184.29771077393843"/>
      <params ls="ds4" mean="335.23873082889094" stddev="117.3341361994894"/>
    </fragilityFunction>
    <fragilityFunction id="rocking_a0p3516" format="continuous" shape="logncdf">
      <imls imt="PGV" minIML="0.01" maxIML="1000"/>
      <params ls="ds1" mean="66.0300981249163" stddev="59.86813988703883"/>
      <params ls="ds2" mean="238.32973694257328" stddev="191.99282748743678"/>
      <params ls="ds3" mean="413.85817066702367" stddev="259.23757634286886"/>
      <params ls="ds4" mean="485.9752058351851" stddev="239.73860543772014"/>
    </fragilityFunction>
    <fragilityFunction id="rocking_a0p3927" format="continuous" shape="logncdf">
      <imls imt="PGV" minIML="0.01" maxIML="1000"/>
      <params ls="ds1" mean="57.898873849135484" stddev="49.729438397554894"/>
      <params ls="ds2" mean="212.55329094924903" stddev="180.1443820568436"/>
      <params ls="ds3" mean="434.6721271335107" stddev="313.6988993758478"/>
      <params ls="ds4" mean="427.4171454328661" stddev="147.70339844400513"/>
    </fragilityFunction>
  </fragilityModel>
</nrml>
