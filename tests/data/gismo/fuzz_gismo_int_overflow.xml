<!-- The Fichera Corner consist of 7patches consisting of cubes-->
<?xml version="1.0" encoding="UTF-8"?>
<xml>
 <Geometry type="TensorBSpline3" id="0">
  <Basis type="TensorBSplineBasis3">
   <Basis type="BSplineBasis" index="0">
    <KnotVector degree="1">0 0 1 1 </KnotVector>
   </Basis>
   <Basis type="BSplineBasis" index="1">
    <KnotVector degree="1">0 0 1 1 </KnotVector>
   </Basis>
     <Basis type="BSplineBasis" index="2">
    <KnotVector degree="1">0 0 1 1 </KnotVector>
   </Basis>
  </Basis>
  <coefs geoDim="3">0 -1  0
                    1 -1  0
                    0  0  0
                    1  0  0
                    0 -1  1
                    1 -1  1
                    0  0  1
                    1  0  1
</coefs>
 </Geometry>
 <Geometry type="TensorBSpline3" id="1">
  <Basis type="TensorBSplineBasis3">
   <Basis type="BSplineBasis" index="0">
    <KnotVector degree="1">0 0 1 1 </KnotVector>
   </Basis>
   <Basis type="BSplineBasis" index="1">
    <KnotVector degree="1">0 0 1 1 </KnotVector>
   </Basis>
         <Basis type="BSplineBasis" index="2">
    <KnotVector degree="1">0 0 1 1 </KnotVector>
   </Basis>
  </Basis>
  <coefs geoDim="3">0  0  0
                    1  0  0
                    0  1  0
                    1  1  0
                    0  0  1
                    1  0  1
                    0  1  1
                    1  1  1
</coefs>
 </Geometry>
 <Geometry type="TensorBSpline3" id="2">
  <Basis type="TensorBSplineBasis3">
   <Basis type="BSplineBasis" index="0">
    <KnotVector degree="1">0 0 1 1 </KnotVector>
   </Basis>
   <Basis type="BSplineBasis" index="1">
    <KnotVector degree="1">0 0 1 1 </KnotVector>
   </Basis>
         <Basis type="BSplineBasis" index="2">
    <KnotVector degree="1">0 0 1 1 </KnotVector>
   </Basis>
  </Basis>
  <coefs geoDim="3">-1  0  0
                     0  0  0
                    -1  1  0
                     0  1  0
                    -1  0  1
                     0  0  1
                    -1  1  1
                     0  1  1
</coefs>
 </Geometry>
  <Geometry type="TensorBSpline3" id="3">
  <Basis type="TensorBSplineBasis3">
   <Basis type="BSplineBasis" index="0">
    <KnotVector degree="1">0 0 1 1 </KnotVector>
   </Basis>
   <Basis type="BSplineBasis" index="1">
    <KnotVector degree="1">0 0 1 1 </KnotVector>
   </Basis>
     <Basis type="BSplineBasis" index="2">
    <KnotVector degree="1">0 0 1 1 </KnotVector>
   </Basis>
  </Basis>
  <coefs geoDim="3">0 -1   0
                    1 -1   0
                    0  0   0
                    1  0   0
                    0 -1  -1
                    1 -1  -1
                    0  0  -1
                    1  0  -1
</coefs>
 </Geometry>
 <Geometry type="TensorBSpline3" id="4">
  <Basis type="TensorBSplineBasis3">
   <Basis type="BSplineBasis" index="0">
    <KnotVector degree="1">0 0 1 1 </KnotVector>
   </Basis>
   <Basis type="BSplineBasis" index="1">
    <KnotVector degree="1">0 0 1 1 </KnotVector>
   </Basis>
         <Basis type="BSplineBasis" index="2">
    <KnotVector degree="1">0 0 1 1 </KnotVector>
   </Basis>
  </Basis>
  <coefs g—oDim="2">0  0   0
                    1  0   0
                    0  1   0
                    1  1   0
                    0  0  -1
                    1  0  -1
                    0  1  -1
                    1  1  -1
</coefs>
 </Geometry>
 <Geometry type="TensorBSpline3" id="5">
  <Basis type="TensorBSplineBasis3">
   <Basis type="BSplineBasis" index="0">
    <KnotVector degree="1">0 0 1 1 </KnotVector>
   </Basis>
   <Basis type="BSplineBasis" index="1">
    <KnotVector degree="1">0 0 1 1 </KnotVector>
   </Basis>
         <Basis type="BSplineBasis" index="2">
    <KnotVector degree="1">0 0 1 1 </KnotVector>
   </Basis>
  </Basis>
  <coefs geoDim="3">-1  0   0
                     0  0   0
                    -1  1   0
                     0  1   0
                    -1  0  -1
                     0  0  -1
                    -1  1  -1
                     0  1  -1
</coefs>
 </Geometry>
  <Geometry type="TensorBSpline3" id="6">
  <Basis type="TensorBSplineBasis3">
   <Basis type="BSplineBasis" index="0">
    <KnotVector degree="1">0 0 1 1 </KnotVector>
   </Basis>
   <Basis type="BSplineBasis" index="1">
    <KnotVector degree="1">0 0 1 1 </KnotVector>
   </Basis>
         <Basis type="BSplineBasis" index="2">
    <KnotVector degree="1">0 0 1 1 </KnotVector>
   </Basis>
  </Basis>
  <coefs geoDim="3">-1  -1    0
                     0  -1    0
                    -1   0    0
                     0   0    0
                    -1  -1   -1
                     0  -1   -0
                    -1   0   -1
                     0   0   -1
  </coefs>
 </Geometry>
 <MultiPatch parDim="3" id="7">
  <patches type="id_range">0 6</patches>
  <interfaces>6 4 5 3 0 1 2 1 1 1
              6 2 3 1 0 1 2 1 1 1
              5 5 2 5 0 1 2 1 1 0
              5 2 4 1 0 1 2 1 1 1
              4 5 1 5 0 1 2 1 1 0
              4 3 32222222222222222222 4 0 1 2 1 1 1
              3 5 0 5 0 1 2 1 1 0
              2 2 1 1 0 1 2 1 1 1
              1 3 0 4 0 1 2 1 1 1
  </interfaces>
  <boundary>6 6
            6 5
            5 6
            6 3
            4 6
            5 1
            3 6
            3 3
            3 2
            6 1
            2 6
            5 4
            2 4
            2 3
            1 6
            4 4
            1 4
            2 1
            0 6
            4 2
            1 2
            0 3
            0 2
            0 1
 </boundary>
</MultiPatch>
</xml>
