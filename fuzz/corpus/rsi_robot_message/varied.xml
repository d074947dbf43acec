<?xml version="1.0"?>
<!-- c -->
<Rob TYPE='KUKA'>
 <IPOC> 00042 </IPOC>
 <Ext><Deep a="1">x</Deep></Ext>
 <RIst C='3' B = "2" A="1" Z='+0.5' Y="-1e-3" X="7"/>
 <Digin> 5 </Digin>
</Rob>
