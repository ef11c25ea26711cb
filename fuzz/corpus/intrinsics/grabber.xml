<?xml version="1.0"?>
<camera><depth><focal_length_x>525</focal_length_x><focal_length_y>525</focal_length_y>
<principal_point_x>319.5</principal_point_x><principal_point_y>239.5</principal_point_y></depth></camera>
