%YAML:1.0
---
!opencv-matrix
   row4999999995 cols: 2
1.0
--$
!opencv-matrix
   row499999   :d: