<ROOT>
   <!-- The ETHERNET object's configuration for loadcomp (docs/kuka_rsi.md). Copy it to
        C:\KRC\ROBOTER\Config\User\Common\SensorInterface and set the ETHERNET object's
        ConfigFile parameter to its name. Each value marked "loadcomp:" must equal the key of
        the cell configuration (config/cell_kuka_ati.yaml). -->
   <CONFIG>
      <IP_NUMBER>192.168.1.2</IP_NUMBER>   <!-- the loadcomp PC on the RSI network (loadcomp: drivers.robot.address, or 0.0.0.0 there) -->
      <PORT>59152</PORT>                   <!-- loadcomp: drivers.robot.port -->
      <SENTYPE>ImFree</SENTYPE>            <!-- loadcomp: drivers.robot.sen_type; a reply of another Type is discarded -->
      <ONLYSEND>FALSE</ONLYSEND>           <!-- loadcomp answers every cycle -->
   </CONFIG>
   <!-- Robot to PC, every interpolation cycle. loadcomp needs DEF_RIst (the actual TCP of the
        active $TOOL in the active $BASE: its feedback); DEF_RSol (the programmed TCP) tells it
        a KRL motion under the corrections; the others are recorded. -->
   <SEND>
      <ELEMENTS>
         <ELEMENT TAG="DEF_RIst" TYPE="DOUBLE" INDX="INTERNAL" />
         <ELEMENT TAG="DEF_RSol" TYPE="DOUBLE" INDX="INTERNAL" />
         <ELEMENT TAG="DEF_AIPos" TYPE="DOUBLE" INDX="INTERNAL" />
         <ELEMENT TAG="DEF_Delay" TYPE="LONG" INDX="INTERNAL" />
      </ELEMENTS>
   </SEND>
   <!-- PC to robot. RKorr (loadcomp: drivers.robot.correction_tag) feeds ETHERNET outputs 1-6,
        wired to POSCORR CorrX..CorrC. HOLDON="1": with absolute corrections a late reply must
        repeat the previous correction; HOLDON="0" would reset it to zero, a jump back to the
        pose of RSI_ON in one cycle. With RSI_ON(#RELATIVE) use HOLDON="0" instead (a repeated
        step moves the robot once more). Stop (loadcomp: drivers.robot.stop_tag) feeds output 7,
        wired to a STOP object that ends RSI_MOVECORR when it is 1: loadcomp sets it once the
        load is at rest at shutdown; HOLDON="0" so that a late reply never stops the robot. -->
   <RECEIVE>
      <ELEMENTS>
         <ELEMENT TAG="RKorr.X" TYPE="DOUBLE" INDX="1" HOLDON="1" />
         <ELEMENT TAG="RKorr.Y" TYPE="DOUBLE" INDX="2" HOLDON="1" />
         <ELEMENT TAG="RKorr.Z" TYPE="DOUBLE" INDX="3" HOLDON="1" />
         <ELEMENT TAG="RKorr.A" TYPE="DOUBLE" INDX="4" HOLDON="1" />
         <ELEMENT TAG="RKorr.B" TYPE="DOUBLE" INDX="5" HOLDON="1" />
         <ELEMENT TAG="RKorr.C" TYPE="DOUBLE" INDX="6" HOLDON="1" />
         <ELEMENT TAG="Stop" TYPE="LONG" INDX="7" HOLDON="0" />
      </ELEMENTS>
   </RECEIVE>
</ROOT>
