<?xml version="1.0" encoding="UTF-8"?>
<xml>
 <Geometry type="TensorNurbs3" id="0">
  <Basis type="TensorNurbsBasis3">
   <Basis type="TensorBSplineBasis3" parDim="3">
    <Basis type="BSplineBasis" index="0">
     <KnotVector degree="2">0 0 0 0.25 0.25 0.5 0.5 0.75 0.75 1 1 1</KnotVector>
    </Basis>
    <Basis type="BSplineBasis" index="1">
     <KnotVector degree="1">0 0 1 1</KnotVector>
    </Basis>
    <Basis type="BSplineBasis" index="2">
     <KnotVector degree="1">0 0 1 1</KnotVector>
    </Basis>
   </Basis>
   <weights>1 0.70710678118654757 1 0.70710678118654757 1 0.70710678118654757 1 0.70710678118654757 1 1 0.70710678118654757 1 0.70710678118654757 1 0.70710678118654757 1 0.70710678118654757 1 1 0.70710678118654757 1 0.70710678118654757 1 0.70710678118654757 1 0.70710678118654757 1 1 0.70710678118654757 1 0.70710678118654757 1 0.70710678118654757 1 0.70710678118654757 1</weights>
  </Basis>
  <coefs geoDim="3">
   1 0 0
   1 1 0
   0 1 0
   -1 1 0
   -1 0 0
   -1 -1 0
   0 -1 0
   1 -1 0
   1 0 0
   1.25 0 0
   1.25 1.25 0
   0 1.25 0
   -1.25 1.25 0
   -1.25 0 0
   -1.25 -1.25 0
   0 -1.25 0
   1.25 -1.25 0
   1.25 0 0
   1 0 1
   1 1 1
   0 1 1
   -1 1 1
   -1 0 1
   -1 -1 1
   0 -1 1
   1 -1 1
   1 0 1
   1.25 0 1
   1.25 1.25 1
   0 1.25 1
   -1.25 1.25 1
   -1.25 0 1
   -1.25 -1.25 1
   0 -1.25 1
   1.25 -1.25 1
   1.25 0 1
  </coefs>
 </Geometry>
</xml>
