<?xml version="1.0"?>
<opencv_storage>
<rpm>300.</rpm>
<seed>7</seed>
<pattern>"A"</pattern>
</opencv_storage>
